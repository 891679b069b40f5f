//! Resolved CFD-DEM coupling: a fictitious-domain immersed boundary after
//! Hager (2014) / Hager et al. and Shirgaonkar et al. (2009), as in CFDEMcoupling's
//! cfdemSolverIB (seed section 3.1.4, eqs 3.24-3.34).
//!
//! One coupled step (seed section 3.1.4, steps 1-3):
//! 1. the fluid steps ignoring the particles;
//! 2. in the cells each particle covers, the rigid-body velocity u_p + omega x r is
//!    imposed, weighted by the covered volume fraction (exact sphere-cube overlap,
//!    [`overlap`], instead of the seed's 1/8 of a cell per covered vertex);
//! 3. a projection restores continuity.
//!
//! Three impositions ([`ForcingScheme`]; a scene picks one with `coupling.forcing`): the
//! seed's volume-fraction blend u <- (1 - alpha) u + alpha u_rb
//! ([`forcing::impose_rigid_velocity`]); the linear interpolated direct forcing on the
//! covered faces (Fadlun et al. 2000, [`forcing::impose_interpolated`] with
//! [`WallProfile::Linear`]); and the default, the quadratic interpolated forcing on every
//! first-layer face ([`WallProfile::Quadratic`]): inside faces rigid, every outside face
//! with an inside axis neighbour (up to one cell out) set from the quadratic profile
//! through the surface and the next two faces along that grid line. (The linear forcing
//! was the default until 2026-12-15; the table below is why it no longer is.)
//!
//! With mean-velocity forcing (periodic arrays, zero-net-flux boxes) the coupling gives the
//! fluid a lead ([`crate::fluid::FluidSolver::set_mean_velocity_lead`]): the bulk velocity
//! the imposition and its projection removed in this step is added to the next predictor's
//! target, so the field at the END of the coupled step carries the target flux. Without it
//! the end-of-step superficial velocity was 0.3-2 % below the target in the Stokes arrays
//! (the drag was then reported at a flux the flow did not have: half of the time-step
//! dependence measured before). In the free-settling and wall boxes (solid fraction
//! < 1e-3) it changes v by less than 1e-4.
//!
//! Measured (2026-12-15, `tests/resolved_ib_study.rs`, with the lead; Stokes array against
//! Zick & Homsy over five sub-cell positions of the centre, mean / spread; d/h = 8.2, 9.7,
//! 11.9 at c = 0.216):
//!
//! | case | linear | quadratic (default) |
//! |---|---|---|
//! | c = 0.125, 8 cells/d | +6.9 / 2.9 % | +0.9 / 1.2 % |
//! | c = 0.125, 10 cells/d | +1.0 / 6.6 % | +0.6 / 1.9 % |
//! | c = 0.125, 12 cells/d | +3.3 / 3.3 % | +0.4 / 0.8 % |
//! | c = 0.216, 8 cells/d | +10.5 / 3.6 % | -0.3 / 2.0 % |
//! | c = 0.216, 10 cells/d | +9.2 / 9.7 % | -1.2 / 1.2 % |
//! | c = 0.216, 12 cells/d | +3.3 / 4.7 % | -0.3 / 0.2 % |
//!
//! Time step at 1, 1/2, 1/4 of the benchmark's (10 cells/d): quadratic c = 0.125 means
//! +0.6, +1.3, +1.7 %, c = 0.216 -1.2, -0.2, +0.3 % (largest |error| over the positions and
//! steps 2.3 %); linear c = 0.216 +9.2, +10.7, +11.5 %: the linear forcing's error is
//! spatial and grows as dt falls. Wall settling (Stokes, d/a = 0.4, three positions) v_w/v_t
//! mean / spread: linear -1.0 / 2.2, -3.3 / 0.8, -2.3 / 0.8 % at 8, 8.8, 9.6 cells/d;
//! quadratic -2.2 / 0.4, -1.7 / 0.4, -1.8 / 0.1 %.
//!
//! Why the linear forcing errs: it leaves first-layer faces 0.5-1 h from the surface free (a
//! different body there, depending on the cut), and forcing them too with a linear profile
//! raised K to +4.7..+23.9 % because a line through the surface and one face out
//! under-predicts the first-layer velocity where the profile curves (the body acts larger);
//! the quadratic profile on the full first layer removes both.
//!
//! Where the quadratic forcing is worse: a FIXED sphere at finite Re on 8 cells per
//! diameter. Isolated sphere, full-tier box, 8 cells/d: Re = 54 Cd 1.6019, +6.05 % against
//! the FEM (linear +3.71 %); Re = 10 Cd 4.4664, +3.64 % (linear +2.08 %, gated at 3 %); at
//! 10 cells/d Re = 54 Cd 1.5660, +3.68 % (linear +2.07 %).
//! Convergence in a small box (periodic 5 d x 5 d cross-section, 3 d up- and 6 d
//! downstream, Re = 54; Cd includes the box's blockage): linear 1.6379, 1.6218, 1.6015,
//! quadratic 1.6775, 1.6197, 1.6107 at 8, 12, 16 cells/d; the step at half makes < 0.3 %
//! (Re = 10, both). So the quadratic error at finite Re is spatial and closes by 12 cells/d:
//! its stencil reaches 1.5-3 h from the surface, while the boundary layer is about one cell
//! thick at 8 cells/d (d / sqrt(Re) = 1.1 h at Re = 54). Where the measure is a ratio or
//! the sphere moves, the two are close: free settling from rest (Re_p = 7.4, 8 cells/d,
//! periodic 8 d x 8 d x 12 d box, 0.12 s) v / v_t(CGW) - 1 = -4.04 % linear, -4.20 %
//! quadratic; wake-drag quick (L/d = 2, 8 cells/d) trailing ratio 0.4933 linear, 0.4940
//! quadratic (FEM 0.4796). So the default is `quadratic` (creeping flow, e.g. proppant in
//! gelled fluids, and a drag that does not depend on where a particle sits in a cell);
//! `linear` (`coupling.forcing = "linear"`) gives less error for fixed spheres at
//! Re_p >= 10 on 8-10 cells per diameter.
//!
//! Measured and not kept: more imposition + projection passes (multi-direct forcing, Luo et
//! al. 2007: each raises K by 1-3 %); a cut-cell mass source in the projection (Kim, Kim &
//! Choi 2001: neutral when cleared after the coupling's projection, since in Stokes flow the
//! next step's projection removes any gradient it adds; -10..-40 % and position dependent
//! when kept for the step's projection); imposing on the unprojected predictor velocity
//! (Uhlmann 2005's order; +1..+2 % over the default, and unstable at c = 0.216, 8 cells per
//! diameter); the quadratic profile on the covered faces only (-6..0 %, position dependent).
//!
//! Run the fluid with the explicit viscous scheme: with Crank-Nicolson the implicit solve
//! lets the fictitious interior exchange momentum within a step (K 35 % low at
//! nu dt/h^2 = 1).
//!
//! The hydrodynamic force and torque come from the momentum the imposition gave the
//! fluid plus the inertia of the fluid inside the particle (Uhlmann 2005), the
//! pressure part from the eq 3.33 pressure term ([`forces`]); buoyancy is eq 3.34.
//! Particles resolved by fewer than 8 cells per diameter are refused.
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

pub use coupling::{fluid_layouts, IbCoupling, ParticleView};
pub use coverage::{
    accumulate_solid_fraction, Coverage, CoveredPoint, MacLayouts, ParticleCoverage, PointLayout,
};
pub use forces::{
    buoyancy, check_resolution, hydrodynamic_force, particle_reynolds, pressure_force,
    sphere_volume, ParticleDiagnostics, MIN_CELLS_PER_DIAMETER,
};
pub use forcing::{
    first_layer_slip, impose_interpolated, impose_rigid_velocity, ForcingScheme, IbForcing,
    MomentumExchange, RigidMotion, WallProfile,
};
pub use free::{step_free_spheres, FreeSphere, FreeSphereBuffers};
pub use overlap::{disk_rectangle_area, sphere_box_overlap};
pub use steady::{run_to_steady, SteadyOptions, SteadyResult};
pub use with_dem::{dem_steps_per_fluid_step, step_with_dem};
