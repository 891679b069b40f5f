//! A resolved (immersed-boundary) coupled run: the fluid, the DEM particles, the IB
//! coupling between them and the coupling interval (seed section 3.1.4).

use crate::coupling::resolved::with_dem::step_with_dem;
use crate::coupling::resolved::{IbCoupling, RigidMotion};
use crate::dem::DemSystem;
use crate::fluid::FluidSolver;
use crate::Result;

/// The fluid, the particles and the immersed-boundary coupling of a resolved scene, with
/// the rigid motions of the particles at the start of the last coupled step: the coupling
/// keeps them privately for the internal-fluid inertia term (Uhlmann 2005), so the run
/// records the same values to checkpoint them.
#[derive(Debug)]
pub struct ResolvedRun {
    fluid: FluidSolver,
    dem: DemSystem,
    ib: IbCoupling,
    /// DEM steps per CFD step.
    interval: usize,
    /// Particle velocities passed to the last coupled step (empty before the first) [m/s].
    last_velocity: Vec<[f64; 3]>,
    /// Particle angular velocities passed to the last coupled step [rad/s].
    last_angular_velocity: Vec<[f64; 3]>,
}

impl ResolvedRun {
    /// Couple `fluid` and `dem` through `ib` with `interval` DEM steps per CFD step. The DEM
    /// step is fixed here: by the time-step guard for a new run (with the coupled runs'
    /// headroom when the scene's step is auto), at the checkpoint's value when `restored`.
    pub(super) fn new(
        fluid: FluidSolver,
        mut dem: DemSystem,
        ib: IbCoupling,
        interval: usize,
        restored: bool,
        auto_dem_dt: bool,
    ) -> Result<Self> {
        if !restored {
            dem.check_time_step()?;
        }
        dem.fix_time_step();
        if auto_dem_dt && !restored {
            dem.refit_time_step_for_coupling()?;
        }
        Ok(Self {
            fluid,
            dem,
            ib,
            interval,
            last_velocity: Vec::new(),
            last_angular_velocity: Vec::new(),
        })
    }

    pub fn fluid(&self) -> &FluidSolver {
        &self.fluid
    }

    pub(super) fn fluid_mut(&mut self) -> &mut FluidSolver {
        &mut self.fluid
    }

    pub fn dem(&self) -> &DemSystem {
        &self.dem
    }

    pub(super) fn dem_mut(&mut self) -> &mut DemSystem {
        &mut self.dem
    }

    pub fn ib(&self) -> &IbCoupling {
        &self.ib
    }

    pub(super) fn ib_mut(&mut self) -> &mut IbCoupling {
        &mut self.ib
    }

    /// DEM steps per CFD step.
    pub fn interval(&self) -> usize {
        self.interval
    }

    /// The CFD step [s]: `interval x` the DEM step.
    pub fn cfd_dt(&self) -> f64 {
        self.interval as f64 * self.dem.dt()
    }

    /// One coupled step (seed 3.1.4 steps 1-3, then the DEM) through
    /// [`step_with_dem`]: the fluid step with the particles' rigid motion imposed and
    /// projected, the hydrodynamic force, torque and buoyancy held on the particles, then
    /// `interval` DEM steps. The motions the coupling then holds as "previous" are
    /// recorded for the checkpoint (buffers reused, no allocation).
    pub(super) fn step(&mut self) -> Result<()> {
        let p = self.dem.particles();
        self.last_velocity.clear();
        self.last_velocity.extend_from_slice(&p.velocity);
        self.last_angular_velocity.clear();
        self.last_angular_velocity
            .extend_from_slice(&p.angular_velocity);
        step_with_dem(&mut self.fluid, &mut self.ib, &mut self.dem, self.interval)?;
        Ok(())
    }

    /// The rigid motions recorded at the last step (velocities, angular velocities).
    pub(super) fn last_motions(&self) -> (&[[f64; 3]], &[[f64; 3]]) {
        (&self.last_velocity, &self.last_angular_velocity)
    }

    /// After a restore: give the fresh coupling the previous rigid motions of the
    /// checkpointed run (recorded at its last step). Particles added since that step have
    /// none, so their first step assumes no velocity change, as in the uninterrupted run.
    pub(super) fn prime(&mut self, velocity: Vec<[f64; 3]>, angular_velocity: Vec<[f64; 3]>) {
        let motions: Vec<Option<RigidMotion>> = velocity
            .iter()
            .zip(&angular_velocity)
            .map(|(&velocity, &angular_velocity)| {
                Some(RigidMotion {
                    velocity,
                    angular_velocity,
                })
            })
            .collect();
        self.ib.set_previous_motions(&motions);
        self.last_velocity = velocity;
        self.last_angular_velocity = angular_velocity;
    }
}
