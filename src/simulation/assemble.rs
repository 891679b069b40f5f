//! From the solvers a scene builder made to the [`Physics`] the scene names: the coupling,
//! its settings, and gravity for every solver (this is the one place gravity is handed out).

use super::resolved::ResolvedRun;
use super::Physics;
use crate::coupling::resolved::IbCoupling;
use crate::coupling::unresolved::{
    CoupledSimulation, CouplingModel, CouplingSettings, DragExchange, UnresolvedCoupling,
    VelocitySampling,
};
use crate::dem::DemSystem;
use crate::fluid::{FluidSolver, VolumeAveraging};
use crate::scene::schema::{self, Coupling, Scene, TimeStep};
use crate::{Error, Result};

/// The unresolved coupling settings a scene asks for (None unless `coupling.type = "unresolved"`).
pub fn unresolved_settings(scene: &Scene) -> Option<CouplingSettings> {
    let Coupling::Unresolved {
        model,
        drag,
        void_fraction,
        interval,
        velocity_sampling,
        drag_exchange,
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
            schema::VelocitySampling::Cell => VelocitySampling::Cell,
        },
        drag_exchange: match drag_exchange {
            schema::DragExchangeName::Explicit => DragExchange::Explicit,
            schema::DragExchangeName::SemiImplicit => DragExchange::SemiImplicit,
        },
    })
}

/// The physics of `scene` from its solvers. Gravity: the DEM has the scene's from its
/// parameters; the fluid gets it here (fluid-only and unresolved runs: one gravity for
/// both phases) or none (resolved runs: the IB coupling gives the particles buoyancy,
/// eq 3.34, from the same gravity).
pub(super) fn physics(
    scene: &Scene,
    dem: Option<DemSystem>,
    fluid: Option<FluidSolver>,
    restored: bool,
) -> Result<Physics> {
    let gravity = scene.gravity;
    // an auto DEM step of a coupled run is fixed through each CFD step, with headroom
    // (`DemSystem::refit_time_step_for_coupling`)
    let auto_dem_dt = matches!(scene.time.dem_dt, TimeStep::Auto(_));
    match (dem, fluid, &scene.coupling) {
        (Some(dem), None, _) => Ok(Physics::Particles(dem)),
        (None, Some(mut fluid), _) => {
            fluid.set_gravity(gravity)?;
            Ok(Physics::Fluid(fluid))
        }
        (Some(dem), Some(fluid), Coupling::Unresolved { .. }) => {
            let settings = unresolved_settings(scene).expect("matched an unresolved coupling");
            Ok(Physics::Unresolved(unresolved(
                fluid,
                dem,
                settings,
                restored,
                auto_dem_dt,
            )?))
        }
        (
            Some(dem),
            Some(mut fluid),
            &Coupling::Resolved {
                forcing, interval, ..
            },
        ) => {
            fluid.set_gravity([0.0; 3])?;
            let mut ib = IbCoupling::new(&fluid);
            ib.gravity = gravity;
            ib.forcing = forcing;
            Ok(Physics::Resolved(ResolvedRun::new(
                fluid,
                dem,
                ib,
                interval,
                restored,
                auto_dem_dt,
            )?))
        }
        (Some(_), Some(_), Coupling::None) => Err(Error::Fault(
            "a scene with particles and a fluid has no coupling: set coupling.type".into(),
        )),
        (None, None, _) => Err(Error::Fault(
            "nothing to simulate: the scene has neither particles nor a fluid".into(),
        )),
    }
}

/// Couple a fluid and a DEM system through [`CoupledSimulation::new`] (the fluid's volume
/// averaging from the model, the DEM's gravity for the fluid, the hydrostatic initial
/// pressure, the void fraction and forces evaluated once so the first CFD solve sees the
/// particles); the DEM step is first fixed at the guard's value (the CFD step is
/// `interval` DEM steps). `restored`: the state came from a checkpoint, so only the
/// settings are applied and nothing is evaluated.
fn unresolved(
    mut fluid: FluidSolver,
    mut dem: DemSystem,
    settings: CouplingSettings,
    restored: bool,
    auto_dem_dt: bool,
) -> Result<CoupledSimulation> {
    if restored {
        fluid.set_volume_averaging(match settings.model {
            CouplingModel::ModelA => VolumeAveraging::ModelA,
            CouplingModel::ModelB => VolumeAveraging::ModelB,
        });
        fluid.set_gravity(dem.params().gravity())?;
        dem.fix_time_step();
        return Ok(CoupledSimulation::from_restored_parts(
            fluid,
            dem,
            UnresolvedCoupling::new(settings)?,
        ));
    }
    dem.check_time_step()?;
    dem.fix_time_step();
    if auto_dem_dt {
        dem.refit_time_step_for_coupling()?;
    }
    CoupledSimulation::new(fluid, dem, settings)
}
