//! Free resolved particles with DEM contacts: the IB coupling drives a [`DemSystem`]
//! the way the unresolved coupling does (seed Figure 3.1, CFDEMcoupling's loop): one
//! IB fluid step (seed 3.1.4 steps 1-3), then the hydrodynamic force + buoyancy (eq 3.34)
//! and torque held on the particles through the DEM's external-force hook over
//! `interval` DEM steps, whose contact law (Hertz-Mindlin, seed eqs 3.3-3.6) handles
//! particle-particle and particle-wall contacts. The particles' weight comes from the
//! DEM's gravity, which must equal the coupling's (buoyancy uses [`IbCoupling::gravity`]).
//!
//! The CFD step is `interval x dem.dt()` exactly, so the impulse the particles receive over
//! one interval is the one the imposition took from the fluid in that step.

use super::coupling::{IbCoupling, ParticleView};
use crate::dem::DemSystem;
use crate::fluid::{FluidSolver, StepReport};
use crate::{Error, Result};

/// Largest number of DEM steps per IB step whose CFD step `interval x dem.dt()` keeps
/// the fluid within `fraction` of its stable step at Courant number `cfl`
/// and the explicit viscous limit h^2 / (16 nu) (the IB is run with the explicit viscous
/// scheme, see the module docs of `resolved`); at least 1.
pub fn dem_steps_per_fluid_step(
    fluid: &FluidSolver,
    dem: &DemSystem,
    cfl: f64,
    fraction: f64,
) -> Result<usize> {
    crate::error::require_positive("dem.dt()", dem.dt())?;
    let limit = fraction * fluid.stable_dt(cfl);
    let nu = fluid.viscosity() / fluid.density();
    let h = fluid.grid().h;
    // Explicit viscous bound h^2 / (16 nu) (fluid::EXPLICIT_VISCOUS_LIMIT).
    let viscous =
        fraction * crate::fluid::EXPLICIT_VISCOUS_LIMIT * h * h / nu.max(f64::MIN_POSITIVE);
    let limit = limit.min(viscous);
    Ok(((limit / dem.dt()).floor() as usize).max(1))
}

/// One coupled step: the IB fluid step with the DEM particles' current rigid motion,
/// then force + buoyancy and torque held on them over `interval` DEM steps.
/// Refused: `interval == 0`, a DEM without a time step, a DEM gravity different from
/// `ib.gravity` (the weight would not match the buoyancy). When the DEM removed
/// particles (destroy boundaries) the coupling's per-particle history is reset.
pub fn step_with_dem(
    fluid: &mut FluidSolver,
    ib: &mut IbCoupling,
    dem: &mut DemSystem,
    interval: usize,
) -> Result<StepReport> {
    if interval == 0 {
        return Err(Error::invalid(
            "coupling.dem_steps_per_fluid_step",
            0,
            "an integer >= 1",
        ));
    }
    if dem.dt() == 0.0 {
        dem.check_time_step()?;
    }
    crate::error::require_positive("dem.dt()", dem.dt())?;
    if dem.params().gravity() != ib.gravity {
        return Err(Error::invalid(
            "dem.gravity with the resolved coupling",
            format!("{:?}", dem.params().gravity()),
            format!(
                "equal to the coupling's gravity {:?} (weight from the DEM, buoyancy eq 3.34 \
                 from the coupling)",
                ib.gravity
            ),
        ));
    }
    let dt = interval as f64 * dem.dt();
    let p = dem.particles();
    for i in 0..p.len() {
        if !p.fixed[i] {
            // rho_p = m / (4/3 pi r^3)
            let density = p.mass[i] / crate::correlations::sphere_volume(p.radius[i]);
            super::free::check_density_ratio(
                "materials.density (free resolved particle)",
                density,
                fluid.density(),
            )?;
        }
    }
    let report = ib.step(
        fluid,
        dt,
        ParticleView {
            position: &p.position,
            velocity: &p.velocity,
            angular_velocity: &p.angular_velocity,
            radius: &p.radius,
        },
    )?;
    let p = dem.particles_mut();
    for (i, d) in ib.diagnostics.iter().enumerate() {
        // Hydrodynamic force (momentum exchange + internal fluid) plus buoyancy, eq 3.34.
        p.external_force[i] = std::array::from_fn(|k| d.force[k] + d.buoyancy[k]);
        p.external_torque[i] = d.torque;
    }
    let removed = dem.removed_count();
    dem.run(interval as u64)?;
    if dem.removed_count() != removed {
        ib.reset_history();
    }
    Ok(report)
}
