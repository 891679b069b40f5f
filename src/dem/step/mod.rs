//! The DEM step, one stage per file: velocity Verlet for translation and rotation (seed
//! eqs 3.1-3.2) in the order of LIGGGHTS' `fix nve/sphere` — half kick and drift
//! ([`integrate`]), wall motion, boundaries, neighbour update ([`neighbours`]), forces
//! (pair contacts [`pair_forces`], wall contacts [`wall_forces`], gravity and the
//! external hook), second half kick, fault check ([`faults`]), insertion
//! ([`insertion`]) and the time-step guard ([`time_step`]), with a spatial renumbering of
//! the particles every `sort_interval` steps before the neighbour update ([`sorting`]);
//! [`energy`] holds the diagnostics. This file is the pipeline that calls them in that order.

mod energy;
mod faults;
mod insertion;
mod integrate;
mod neighbours;
mod pair_forces;
mod sorting;
pub(crate) mod time_step;
mod wall_forces;

use super::state::{DemSystem, DriftFlags};
use crate::Result;
use std::time::Instant;

/// CHUNK of particles handled by one rayon task in the force and integration passes.
const CHUNK: usize = 512;

/// Particles per block of the single-thread pipeline of the three force passes (a
/// multiple of CHUNK; measured at N = 50 000: 1024 beats 512, 2048 and 8192).
const PIPELINE_BLOCK: usize = 2 * CHUNK;
impl DemSystem {
    /// Prepare a run: guard, neighbour list, initial overlap check, forces at t = 0.
    fn setup(&mut self) -> Result<()> {
        self.check_time_step()?;
        self.neighbors.skin = self.skin();
        self.rebuild()?;
        // again with the contacts the list now holds (the contact-damping bound; a shorter
        // auto step keeps the skin valid)
        self.check_time_step()?;
        self.check_initial_overlaps()?;
        self.reset_predicted_velocities();
        self.compute_forces(0.0, None, false)?;
        self.previous_force.clone_from(&self.particles.force);
        self.previous_torque.clone_from(&self.particles.torque);
        self.ready = true;
        Ok(())
    }

    /// Advance by `n` steps. Inside the run the second half kick of one step and the first
    /// half kick and drift of the next are done in one pass over the particles (the same
    /// arithmetic in the same order as two passes, so the result is bit-identical to `n`
    /// calls of [`DemSystem::step`]); the state is synchronised again when it returns.
    pub fn run(&mut self, n: u64) -> Result<()> {
        self.refresh_external_flag();
        // run on a rayon worker: the parallel passes inside then start without a
        // cross-thread hand-off each (which costs a scheduler slice on a loaded machine)
        let mut result = Ok(());
        rayon::scope(|_| {
            for k in 0..n {
                if let Err(e) = self.step_inner(k + 1 < n) {
                    self.drifted = None;
                    result = Err(e);
                    return;
                }
            }
        });
        result
    }

    /// One DEM step of `dt`.
    pub fn step(&mut self) -> Result<()> {
        self.refresh_external_flag();
        let mut result = Ok(());
        rayon::scope(|_| result = self.step_inner(false));
        result
    }

    /// One step; with `may_fuse` the next step's first half kick and drift are done in this
    /// step's force gather (when nothing between the two steps needs synchronised velocities).
    fn step_inner(&mut self, may_fuse: bool) -> Result<()> {
        if !self.ready {
            self.setup()?;
        }
        let dt = self.dt();
        let t0 = Instant::now();
        let drift = match self.drifted.take() {
            Some(flags) => flags,
            None => self.first_half_and_drift(dt),
        };
        let (any_destroyed, moved) = (drift.gone, drift.moved);
        self.last_speed_sq = drift.speed_sq;
        self.neighbors.add_travel(dt * drift.speed_sq.sqrt());
        for w in &mut self.walls {
            for d in 0..3 {
                w.displacement[d] += w.velocity[d] * dt;
            }
        }
        if any_destroyed {
            self.destroy_outside();
        }
        self.timers.integrate += t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        if self.sort_is_due() {
            self.sort_spatially();
        }
        if self.rebuild_pending
            || moved
            || !self.neighbors.verlet_is_valid(&self.particles.position)
            || self.walls_moved_beyond_skin()
        {
            self.rebuild()?;
        }
        self.timers.neighbor += t1.elapsed().as_secs_f64();

        // the factories and the time-step guard at the end of this step need the
        // synchronised state, so the next drift is fused only when neither runs
        let fuse = may_fuse
            && self.factories.is_empty()
            && !(self.step_count + 1).is_multiple_of(self.params.guard_interval);
        self.compute_forces(dt, Some(dt), fuse)?;
        self.time += dt;
        self.step_count += 1;

        if !self.factories.is_empty() {
            self.run_factories()?;
        }
        if self.step_count.is_multiple_of(self.params.guard_interval) {
            self.check_time_step()?;
        }
        Ok(())
    }

    /// Whether any external force or torque is non-zero (adding +0 changes no sum except
    /// the sign of a zero, so skipping all-zero hooks keeps run and step identical).
    fn refresh_external_flag(&mut self) {
        let p = &self.particles;
        let nonzero = |v: &[[f64; 3]]| v.iter().any(|x| x.iter().any(|&c| c != 0.0));
        self.external_active = nonzero(&p.external_force)
            || nonzero(&p.external_torque)
            || p.external_drag.iter().any(|&b| b != 0.0);
    }

    /// Contact, gravity and external forces; with `kick = Some(dt)` also the second half kick,
    /// and with `fuse` then also the next step's first half kick and drift (flags in
    /// `self.drifted`). `history_dt` is the step used to integrate tangential histories (0
    /// at set-up, as LIGGGHTS does not update histories during set-up).
    fn compute_forces(&mut self, history_dt: f64, kick: Option<f64>, fuse: bool) -> Result<()> {
        // order of every per-particle sum: own pairs (i < j), walls in order, reactions of
        // pairs (j > i) in order of i, gravity, external hook -- independent of threads
        self.ensure_near_list();
        let n = self.particles.len();
        // One thread: the three passes block by block, so a block's data is still in cache
        // when it is gathered and kicked. This is safe because a block's pairs reach only
        // particles of later blocks (j > i) and its reactions come only from earlier
        // particles, and it does the same sums in the same order as the whole-array passes
        // that run with more threads (bit-identical results).
        let block = if rayon::current_num_threads() == 1 {
            PIPELINE_BLOCK
        } else {
            n.max(1)
        };
        self.block_force.resize(block.min(n), [0.0; 3]);
        self.block_torque.resize(block.min(n), [0.0; 3]);
        let (mut suspicious, mut drift_flags) = (false, None::<DriftFlags>);
        let mut b0 = 0;
        while b0 < n || (n == 0 && b0 == 0) {
            let b1 = (b0 + block).min(n);
            let t0 = Instant::now();
            self.pair_pass(history_dt, b0..b1);
            let t1 = Instant::now();
            self.wall_pass(history_dt, b0..b1);
            let t2 = Instant::now();
            let (bad, flags) = self.gather_body_forces_and_kick(kick, fuse, b0..b1);
            self.timers.pair_forces += (t1 - t0).as_secs_f64();
            self.timers.wall_forces += (t2 - t1).as_secs_f64();
            self.timers.integrate += t2.elapsed().as_secs_f64();
            suspicious |= bad;
            drift_flags = match (drift_flags, flags) {
                (Some(a), Some(b)) => Some(a.merge(b)),
                (a, b) => a.or(b),
            };
            if b1 == n {
                break;
            }
            b0 = b1;
        }
        if suspicious {
            self.check_faults()?;
        }
        self.drifted = drift_flags;
        Ok(())
    }

    /// Re-evaluate all forces at the current state without moving anything or changing
    /// contact histories (for benchmarks and for couplings that changed external forces).
    pub fn recompute_forces(&mut self) -> Result<()> {
        self.refresh_external_flag();
        if !self.ready {
            self.setup()?;
        }
        self.compute_forces(0.0, None, false)
    }

    /// Rebuild the neighbour and wall lists now (for benchmarks, and after particles were
    /// moved by hand: the near list only trusts the travel bound of the step itself).
    pub fn rebuild_neighbors(&mut self) -> Result<()> {
        if !self.ready {
            self.setup()?;
        }
        self.rebuild()
    }
}
