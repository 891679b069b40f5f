//! The unresolved coupling of a scene: settings from `[coupling]`, and one coupled
//! step (seed Figure 3.1: CFD solve -> void fraction -> coupling forces -> DEM
//! sub-steps) through `crate::coupling::unresolved::UnresolvedCoupling`.
//!
//! The coupling reads the two phases through its `FluidPhase` / `ParticlePhase`
//! traits, which `FluidSolver` and `DemSystem` implement in
//! `crate::coupling::unresolved::simulation` (the benchmarks' physics, including the
//! wall-cell pressure gradient and the destroyed-particle void fraction). The resolved coupling's step and its restart state
//! are at the end.

use super::schema::{self, Coupling, Scene};
use crate::coupling::resolved::with_dem::step_with_dem;
use crate::coupling::resolved::{IbCoupling, RigidMotion};
use crate::coupling::unresolved::{
    CoupledSimulation, CouplingModel, CouplingSettings, UnresolvedCoupling, VelocitySampling,
};
use crate::dem::DemSystem;
use crate::fluid::{FluidSolver, VolumeAveraging};
use crate::Result;

/// The coupling settings a scene asks for (None unless `coupling.type = "unresolved"`).
pub fn unresolved_settings(scene: &Scene) -> Option<CouplingSettings> {
    let Coupling::Unresolved {
        model,
        drag,
        void_fraction,
        interval,
        velocity_sampling,
    } = &scene.coupling
    else {
        return None;
    };
    Some(CouplingSettings {
        model: match model {
            schema::CouplingModel::A => CouplingModel::ModelA,
            schema::CouplingModel::B => CouplingModel::ModelB,
        },
        drag: *drag,
        scheme: *void_fraction,
        dem_steps_per_cfd_step: *interval,
        velocity_sampling: match velocity_sampling {
            schema::VelocitySampling::Kernel => VelocitySampling::Kernel,
            schema::VelocitySampling::Smoothed => VelocitySampling::smoothed(),
        },
    })
}

/// Couple a freshly built fluid and DEM system through
/// [`CoupledSimulation::new`], as the unresolved benchmarks do (the fluid's volume
/// averaging from the model, one gravity for both phases, the hydrostatic initial
/// pressure, the void fraction and forces evaluated once so the first CFD solve sees
/// the particles); the DEM step is first fixed at the guard's value (the CFD step is
/// `interval` DEM steps). `restored`: the state came from a checkpoint, so only the
/// settings are applied and nothing is evaluated. The fluid reaches the coupling
/// through its own `FluidPhase` implementation, the same physics as the benchmarks.
pub fn couple(
    fluid: FluidSolver,
    mut dem: DemSystem,
    settings: CouplingSettings,
    restored: bool,
) -> Result<CoupledSimulation> {
    if restored {
        let mut fluid = fluid;
        fluid.volume_averaging = match settings.model {
            CouplingModel::ModelA => VolumeAveraging::ModelA,
            CouplingModel::ModelB => VolumeAveraging::ModelB,
        };
        fluid.gravity = dem.params().gravity();
        dem.fix_time_step();
        return Ok(CoupledSimulation {
            fluid,
            dem,
            coupling: UnresolvedCoupling::new(settings)?,
        });
    }
    dem.check_time_step()?;
    dem.fix_time_step();
    CoupledSimulation::new(fluid, dem, settings)
}

/// One coupled step: a CFD step of `interval x dem.dt`, then `interval` DEM steps.
pub fn step(
    coupling: &mut UnresolvedCoupling,
    fluid: &mut FluidSolver,
    dem: &mut DemSystem,
) -> Result<()> {
    coupling.step(fluid, dem)
}

/// The resolved coupling of a scene, with the rigid motions of the particles at the
/// start of the last coupled step: [`IbCoupling`] keeps them privately for the
/// internal-fluid inertia term (Uhlmann 2005), so the scene records the same values
/// to checkpoint them.
#[derive(Debug)]
pub struct ResolvedCoupling {
    pub ib: IbCoupling,
    /// Particle velocities passed to the last `IbCoupling::step` (empty before the first) [m/s].
    pub last_velocity: Vec<[f64; 3]>,
    /// Particle angular velocities passed to the last `IbCoupling::step` [rad/s].
    pub last_angular_velocity: Vec<[f64; 3]>,
}

/// Set up the resolved (immersed-boundary) coupling: the particles carry gravity and
/// get buoyancy (eq 3.34) from the coupling, so the fluid's own gravity is zero; the
/// DEM step is fixed at the guard's value (at the checkpoint's when `restored`) and
/// the CFD step is `interval` DEM steps.
pub fn couple_resolved(
    fluid: &mut FluidSolver,
    dem: &mut DemSystem,
    scene: &Scene,
    restored: bool,
) -> Result<ResolvedCoupling> {
    fluid.gravity = [0.0; 3];
    let mut ib = IbCoupling::new(fluid);
    ib.gravity = scene.gravity;
    if let Coupling::Resolved { forcing, .. } = scene.coupling {
        ib.forcing = forcing;
    }
    if !restored {
        dem.check_time_step()?;
    }
    dem.fix_time_step();
    Ok(ResolvedCoupling {
        ib,
        last_velocity: Vec::new(),
        last_angular_velocity: Vec::new(),
    })
}

/// After a restore: give the fresh [`IbCoupling`] the previous rigid motions of the
/// checkpointed run (`last_velocity`, `last_angular_velocity`, recorded at its last
/// step). Particles added since that step have none, so their first step assumes no
/// velocity change, as in the uninterrupted run.
pub fn prime_resolved(resolved: &mut ResolvedCoupling) {
    let motions: Vec<Option<RigidMotion>> = resolved
        .last_velocity
        .iter()
        .zip(&resolved.last_angular_velocity)
        .map(|(&velocity, &angular_velocity)| {
            Some(RigidMotion {
                velocity,
                angular_velocity,
            })
        })
        .collect();
    resolved.ib.set_previous_motions(&motions);
}

/// One resolved coupled step (seed 3.1.4 steps 1-3, then the DEM) through
/// [`crate::coupling::resolved::step_with_dem`]: the fluid step with the particles'
/// rigid motion imposed and projected, the hydrodynamic force, torque and buoyancy held
/// on the particles, then `interval` DEM steps. The motions the coupling then holds as
/// "previous" are recorded for the checkpoint (buffers reused, no allocation).
pub fn step_resolved(
    resolved: &mut ResolvedCoupling,
    fluid: &mut FluidSolver,
    dem: &mut DemSystem,
    interval: usize,
) -> Result<()> {
    let p = dem.particles();
    resolved.last_velocity.clear();
    resolved.last_velocity.extend_from_slice(&p.velocity);
    resolved.last_angular_velocity.clear();
    resolved
        .last_angular_velocity
        .extend_from_slice(&p.angular_velocity);
    step_with_dem(fluid, &mut resolved.ib, dem, interval)?;
    Ok(())
}
