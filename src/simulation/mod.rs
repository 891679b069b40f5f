//! The run-time driver: one [`Simulation`] for every kind of scene (particles only, fluid
//! only, unresolved or resolved CFD-DEM), built by [`crate::scene::build`] and stepped by
//! `proppant run`, the V&V benchmarks and the tests alike.
//!
//! A simulation holds the validated scene and exactly the physics it names ([`Physics`]):
//! a scene without `[fluid]` has no grid, one without `[[particles]]` no DEM system. It is
//! the one owner of
//! - gravity: the scene's `gravity` reaches the solvers in one place ([`assemble`]): the DEM
//!   always, the fluid's body force in fluid-only and unresolved runs (one gravity for both
//!   phases, seed eq 3.12), the immersed-boundary coupling's buoyancy (eq 3.34) in resolved
//!   runs, whose fluid then carries none (the particles get weight and buoyancy);
//! - the time steps: the DEM step (fixed by the time-step guard at assembly) and the CFD
//!   step, `interval x` the DEM step for both couplings ([`Simulation::dt`]).
//!
//! One coupled step reads as the seed's Figure 3.1 (unresolved: CFD solve, void fraction,
//! coupling forces, DEM sub-steps; resolved, section 3.1.4: fluid step, imposition of the
//! rigid motion, projection, forces, DEM sub-steps), and [`Simulation::stage_times`] gives
//! the wall time of every stage, for every kind of scene.
//!
//! Checkpoints of the whole state are in [`checkpoint`].

mod assemble;
pub mod checkpoint;
mod resolved;
mod stages;

pub use assemble::unresolved_settings;
pub use resolved::ResolvedRun;
pub use stages::StageTime;

use crate::coupling::resolved::IbCoupling;
use crate::coupling::unresolved::{CoupledSimulation, UnresolvedCoupling};
use crate::dem::DemSystem;
use crate::fluid::{FluidSolver, StepReport};
use crate::scene::schema::{Scene, TimeStep};
use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What the builder allocated (reported by `proppant check` and used by tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BuildReport {
    /// Particles inserted at the start.
    pub particle_count: usize,
    /// Fluid cells allocated (0 without `[fluid]`).
    pub fluid_cells: usize,
    /// Bytes of per-particle state (the DEM arrays at build time).
    pub particle_bytes: usize,
    /// Bytes of per-cell fluid state (0 without `[fluid]`).
    pub fluid_bytes: usize,
    /// A DEM system (and with it neighbour lists) exists.
    pub has_dem: bool,
}

/// The physics of one scene: what the scene names, nothing else.
#[derive(Debug)]
pub enum Physics {
    /// A DEM-only scene.
    Particles(DemSystem),
    /// A fluid-only scene.
    Fluid(FluidSolver),
    /// Particles and fluid through the unresolved coupling (`coupling.type = "unresolved"`).
    Unresolved(CoupledSimulation),
    /// Particles and fluid through the immersed boundary (`coupling.type = "resolved"`).
    Resolved(ResolvedRun),
}

/// A scene's solver objects and the step that advances them.
#[derive(Debug)]
pub struct Simulation {
    scene: Scene,
    /// The scene file's directory: STL paths are relative to it.
    scene_dir: PathBuf,
    report: BuildReport,
    physics: Physics,
    /// Wall seconds of the fluid steps of a fluid-only scene (the couplings time their own).
    fluid_seconds: f64,
    /// The report of the last fluid step of a fluid-only scene (None before the first).
    last_fluid_step: Option<StepReport>,
}

impl Simulation {
    /// Assemble the simulation of `scene` from the solvers the scene builder made
    /// (`restored`: their state came from a checkpoint, so nothing is evaluated or
    /// re-guarded). Refuses particles and a fluid without a coupling.
    pub(crate) fn assemble(
        scene: Scene,
        scene_dir: PathBuf,
        report: BuildReport,
        dem: Option<DemSystem>,
        fluid: Option<FluidSolver>,
        restored: bool,
    ) -> Result<Simulation> {
        let physics = assemble::physics(&scene, dem, fluid, restored)?;
        Ok(Simulation {
            scene,
            scene_dir,
            report,
            physics,
            fluid_seconds: 0.0,
            last_fluid_step: None,
        })
    }

    /// The validated scene this was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene file's directory (STL paths are relative to it).
    pub fn scene_dir(&self) -> &Path {
        &self.scene_dir
    }

    /// What the builder allocated.
    pub fn report(&self) -> &BuildReport {
        &self.report
    }

    /// The physics this scene runs.
    pub fn physics(&self) -> &Physics {
        &self.physics
    }

    /// Gravity [m/s^2] (the scene's; every solver got it from here).
    pub fn gravity(&self) -> [f64; 3] {
        self.scene.gravity
    }

    /// The DEM system, when the scene has particles.
    pub fn dem(&self) -> Option<&DemSystem> {
        match &self.physics {
            Physics::Particles(d) => Some(d),
            Physics::Fluid(_) => None,
            Physics::Unresolved(c) => Some(c.dem()),
            Physics::Resolved(r) => Some(r.dem()),
        }
    }

    /// The DEM system, mutable (to change a particle's state between steps).
    pub fn dem_mut(&mut self) -> Option<&mut DemSystem> {
        match &mut self.physics {
            Physics::Particles(d) => Some(d),
            Physics::Fluid(_) => None,
            Physics::Unresolved(c) => Some(c.dem_mut()),
            Physics::Resolved(r) => Some(r.dem_mut()),
        }
    }

    /// The fluid solver, when the scene has a `[fluid]` section.
    pub fn fluid(&self) -> Option<&FluidSolver> {
        match &self.physics {
            Physics::Particles(_) => None,
            Physics::Fluid(f) => Some(f),
            Physics::Unresolved(c) => Some(c.fluid()),
            Physics::Resolved(r) => Some(r.fluid()),
        }
    }

    /// The fluid solver, mutable.
    pub fn fluid_mut(&mut self) -> Option<&mut FluidSolver> {
        match &mut self.physics {
            Physics::Particles(_) => None,
            Physics::Fluid(f) => Some(f),
            Physics::Unresolved(c) => Some(c.fluid_mut()),
            Physics::Resolved(r) => Some(r.fluid_mut()),
        }
    }

    /// The unresolved coupled run (fluid, particles, coupling), when
    /// `coupling.type = "unresolved"`.
    pub fn coupled(&self) -> Option<&CoupledSimulation> {
        match &self.physics {
            Physics::Unresolved(c) => Some(c),
            _ => None,
        }
    }

    /// The unresolved coupled run, mutable (e.g. for its momentum balance).
    pub fn coupled_mut(&mut self) -> Option<&mut CoupledSimulation> {
        match &mut self.physics {
            Physics::Unresolved(c) => Some(c),
            _ => None,
        }
    }

    /// The unresolved coupling, when `coupling.type = "unresolved"`.
    pub fn unresolved(&self) -> Option<&UnresolvedCoupling> {
        self.coupled().map(|c| c.coupling())
    }

    /// The immersed-boundary coupling (its per-particle force diagnostics), when
    /// `coupling.type = "resolved"`.
    pub fn ib(&self) -> Option<&IbCoupling> {
        match &self.physics {
            Physics::Resolved(r) => Some(r.ib()),
            _ => None,
        }
    }

    /// The immersed-boundary coupling, mutable (e.g. its far-field velocity for Re_p, or to
    /// forget its history).
    pub fn ib_mut(&mut self) -> Option<&mut IbCoupling> {
        match &mut self.physics {
            Physics::Resolved(r) => Some(r.ib_mut()),
            _ => None,
        }
    }

    /// The resolved coupled run, when `coupling.type = "resolved"`.
    pub fn resolved(&self) -> Option<&ResolvedRun> {
        match &self.physics {
            Physics::Resolved(r) => Some(r),
            _ => None,
        }
    }

    /// Simulated time [s] (the DEM's when there are particles).
    pub fn time(&self) -> f64 {
        match (self.dem(), self.fluid()) {
            (Some(d), _) => d.time(),
            (None, Some(f)) => f.time(),
            (None, None) => 0.0,
        }
    }

    /// Steps taken: DEM steps with particles, CFD steps for a fluid-only scene.
    pub fn steps(&self) -> u64 {
        match (self.dem(), self.fluid()) {
            (Some(d), _) => d.step_count(),
            (None, Some(f)) => f.steps(),
            (None, None) => 0,
        }
    }

    /// The step the next [`Self::step`] takes [s]: the DEM step, `interval x` the DEM step
    /// for a coupled scene, the CFD step for a fluid-only one (0 before the first DEM step
    /// in auto mode).
    pub fn dt(&self) -> f64 {
        match &self.physics {
            Physics::Particles(d) => d.dt(),
            Physics::Fluid(f) => self.fluid_dt(f),
            Physics::Unresolved(c) => c.cfd_dt(),
            Physics::Resolved(r) => r.cfd_dt(),
        }
    }

    /// The CFD step of a fluid-only scene [s]: `time.cfd_dt`, or for `"auto"` the fluid's
    /// own automatic step (the CFL step at `time.cfl`, shortened to the explicit viscous
    /// limit when that is within a factor 2: `FluidSolver::adaptive_dt`); the step that
    /// would pass `time.end` is shortened to end there (a fluid-only run has no DEM step
    /// that fixes its steps).
    fn fluid_dt(&self, f: &FluidSolver) -> f64 {
        let dt = match self.scene.time.cfd_dt {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Auto(_) => f.adaptive_dt(),
        };
        // (a remaining time within a millionth of a step of dt is round-off of the sum)
        let remaining = self.scene.time.end - f.time();
        if remaining > 0.0 && remaining < (1.0 - 1e-6) * dt {
            remaining
        } else {
            dt
        }
    }

    /// The report of the last step of a fluid-only scene (CFL number, projection and
    /// divergence, viscous iterations); None before the first step or for other scenes.
    pub fn last_fluid_step(&self) -> Option<&StepReport> {
        self.last_fluid_step.as_ref()
    }

    /// Advance by one step: a DEM step, a CFD step for a fluid-only scene, or one coupled
    /// step (a CFD step and its `interval` DEM sub-steps).
    pub fn step(&mut self) -> Result<()> {
        // a coupled scene's auto DEM step is re-fixed before each CFD step (the guard's
        // limit with headroom), constant within it
        let auto_dem_dt = matches!(self.scene.time.dem_dt, TimeStep::Auto(_));
        let fluid_dt = match &self.physics {
            Physics::Fluid(f) => Some(self.fluid_dt(f)),
            _ => None,
        };
        match &mut self.physics {
            Physics::Particles(d) => d.step(),
            Physics::Fluid(f) => {
                let dt = fluid_dt.unwrap_or(f64::NAN);
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(Error::invalid(
                        "time.cfd_dt = \"auto\"",
                        dt,
                        "a finite CFL step: the fluid is at rest with no forcing or inflow; give time.cfd_dt in seconds",
                    ));
                }
                let t0 = Instant::now();
                let report = f.step(dt)?;
                self.fluid_seconds += t0.elapsed().as_secs_f64();
                self.last_fluid_step = Some(report);
                Ok(())
            }
            Physics::Unresolved(c) => {
                if auto_dem_dt {
                    c.dem_mut().refit_time_step_for_coupling()?;
                }
                c.step()
            }
            Physics::Resolved(r) => {
                if auto_dem_dt {
                    r.dem_mut().refit_time_step_for_coupling()?;
                }
                r.step()
            }
        }
    }

    /// How many of the next `most` steps [`Self::advance`] may take at once so that the
    /// simulated time stays below `end` before each of them (the driver's stop rule,
    /// `time < end - 1e-6 dt`): a DEM-only scene between two guard evaluations (the step
    /// is constant there) counts them exactly, with the DEM's own sum `time += dt`; any
    /// other scene (the coupled and fluid steps change) takes one step at a time.
    pub fn steps_before(&self, end: f64, most: u64) -> u64 {
        let Physics::Particles(d) = &self.physics else {
            return most.min(1);
        };
        let dt = d.dt();
        if !d.is_ready() || dt.is_nan() || dt <= 0.0 {
            return most.min(1);
        }
        let guard = d.params().guard_interval().max(1);
        let most = most.min(guard - d.step_count() % guard);
        let (mut time, mut steps) = (d.time(), 0);
        while steps < most && time < end - 1e-6 * dt {
            time += dt;
            steps += 1;
        }
        steps
    }

    /// Advance by `n` steps; a DEM-only scene takes them in one [`DemSystem::run`] (the
    /// second half kick of a step and the first of the next in one pass over the
    /// particles, bit-identical to `n` calls of [`Self::step`]).
    pub fn advance(&mut self, n: u64) -> Result<()> {
        match &mut self.physics {
            Physics::Particles(d) => d.run(n),
            _ => {
                for _ in 0..n {
                    self.step()?;
                }
                Ok(())
            }
        }
    }

    /// Advance by `n` steps, from inside the thread pool (stepping from outside it hands
    /// every step to the pool and back: a thread switch per step). A caller that steps
    /// one at a time in its own loop does best to run that loop in `rayon::scope` too.
    pub fn run_steps(&mut self, n: u64) -> Result<()> {
        rayon::scope(|_| {
            for _ in 0..n {
                self.step()?;
            }
            Ok(())
        })
    }

    /// Wall seconds spent in each stage of the step since the start (or the restart),
    /// in the order the step runs them.
    pub fn stage_times(&self) -> Vec<StageTime> {
        stages::of(&self.physics, self.fluid_seconds)
    }
}
