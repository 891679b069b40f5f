//! Resolved CFD-DEM coupling: a fictitious-domain immersed boundary after
//! Hager (2014) / Hager et al. and Shirgaonkar et al. (2009), as in CFDEMcoupling's
//! cfdemSolverIB (seed section 3.1.4, eqs 3.24-3.34).
//!
//! One coupled step (seed section 3.1.4, steps 1-3):
//! 1. the fluid steps ignoring the particles;
//! 2. in the cells each particle covers, the rigid-body velocity u_p + omega x r is
//!    imposed by the chosen IB forcing ([`forcing`]; [`ForcingScheme`], a scene picks one
//!    with `coupling.forcing`: `quadratic`, the default, `linear` or `volume-fraction`),
//!    with covered volume fractions from the exact sphere-cube overlap ([`overlap`]) instead
//!    of the seed's 1/8 of a cell per covered vertex;
//! 3. a projection restores continuity.
//!
//! With mean-velocity forcing (periodic arrays, zero-net-flux boxes) the coupling gives the
//! fluid a lead ([`crate::fluid::FluidSolver::set_mean_velocity_lead`]): the bulk velocity
//! the imposition and its projection removed in this step is added to the next predictor's
//! target, so the field at the END of the coupled step carries the target flux.
//!
//! Use: build an [`IbCoupling`] on a `FluidSolver` (fluid gravity zero), set its `gravity` and `forcing`, and call [`IbCoupling::step`] once per fluid
//! step with the particles' [`ParticleView`]; [`steady`], [`free`] and [`with_dem`] wrap
//! that for fixed, free and DEM-moved particles. The accuracy of the forcings (Stokes
//! arrays, wall settling, isolated and tandem spheres) is measured by the resolved
//! benchmarks of the V&V suite.
//!
//! Run the fluid with the explicit viscous scheme: with Crank-Nicolson the implicit solve
//! lets the fictitious interior exchange momentum within a step (K 35 % low at
//! nu dt/h^2 = 1).
//!
//! The hydrodynamic force and torque come from the momentum the imposition gave the
//! fluid plus the change of the momentum of the fluid inside the particle, measured from
//! the field (Kempe & Froehlich 2012), the pressure part from the eq 3.33 pressure term
//! ([`forces`]); buoyancy is eq 3.34. Free spheres are stable down to a density ratio of
//! 0.7 ([`free::MIN_DENSITY_RATIO`], 0.75, refuses lighter ones). Particles resolved by
//! fewer than 8 cells per diameter are refused.
//!
//! Modules: [`overlap`] (geometry), [`coverage`] (which faces/cells a particle
//! covers), [`forcing`] (velocity imposition + momentum exchange), [`forces`]
//! (force/torque assembly, split, buoyancy, Re_p, resolution guard), [`coupling`]
//! (the step on a `FluidSolver`), [`steady`] (fixed/prescribed particles to steady
//! state), [`free`] (free spheres without contacts), [`with_dem`] (free particles moved
//! by the DEM with its contacts, force held over the coupling interval).

pub mod coupling;
pub mod coverage;
pub mod forces;
pub mod forcing;
pub mod free;
pub mod overlap;
pub mod steady;
pub mod with_dem;

pub use coupling::{fluid_layouts, IbCoupling, IbStageTimes, ParticleView};
pub use coverage::{
    accumulate_solid_fraction, Coverage, CoveredPoint, MacLayouts, ParticleCoverage, PointLayout,
};
pub use forces::{
    buoyancy, check_resolution, fluid_momentum, hydrodynamic_force, pressure_force, FluidMomentum,
    ParticleDiagnostics, MIN_CELLS_PER_DIAMETER,
};
pub use forcing::{
    first_layer_slip, impose_interpolated, impose_rigid_velocity, ForcingScheme, IbForcing,
    MomentumExchange, RigidMotion, WallProfile,
};
pub use free::{step_free_spheres, FreeSphere, FreeSphereBuffers};
pub use overlap::{disk_rectangle_area, sphere_box_overlap};
pub use steady::{run_to_steady, SteadyOptions, SteadyResult};
pub use with_dem::{dem_steps_per_fluid_step, step_with_dem};
