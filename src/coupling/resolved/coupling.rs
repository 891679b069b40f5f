//! The immersed-boundary coupling on the fluid solver's grid (seed section 3.1.4,
//! steps 1-3, as in CFDEMcoupling's cfdemSolverIB after Hager 2014):
//!
//! 1. `fluid.step(dt)`: the fluid advances ignoring the particles (the fictitious
//!    fluid inside each particle is advanced too);
//! 2. every particle's rigid-body velocity u_p + omega x r is imposed on the MAC faces it
//!    covers ([`super::forcing`]; by default inside faces rigid and every first-layer face
//!    set from a quadratic profile, [`ForcingScheme`]);
//! 3. `fluid.project(dt)` restores continuity (`p += phi`).
//!
//! Then per particle: hydrodynamic force and torque by momentum exchange plus the change
//! of the fluid's momentum in the particle's volume, measured on the field before and after
//! the step (Kempe & Froehlich 2012), the pressure part (seed eq 3.33, pressure
//! term), the viscous rest, buoyancy (eq 3.34) and Re_p ([`super::forces`]).
//!
//! The fluid must run with `gravity = [0, 0, 0]`: its pressure is then the dynamic
//! pressure and gravity reaches the particles through [`IbCoupling::gravity`] as the
//! buoyancy of eq 3.34 (CFDEM's convention); with gravity in the fluid as well the
//! hydrostatic force would be counted twice, so that is refused.

use super::coverage::{MacLayouts, ParticleCoverage, PointLayout};
use super::forces::{
    buoyancy, check_resolution, fluid_momentum, hydrodynamic_force, pressure_force, FluidMomentum,
    ParticleDiagnostics,
};
use super::forcing::{ForcingScheme, MomentumExchange, RigidMotion};
use crate::correlations::particle_reynolds;
use crate::fluid::{FluidSolver, StepReport};
use crate::{Error, Result};
use rayon::prelude::*;
use std::time::Instant;

/// The point layouts of a [`FluidSolver`]: compact cell-centred pressure, ghost-padded faces.
pub fn fluid_layouts(fluid: &FluidSolver) -> MacLayouts {
    let periodic: [bool; 3] = std::array::from_fn(|a| fluid.boundaries().periodic(a));
    let grid = fluid.grid();
    let ghosts = 1;
    let faces: [PointLayout; 3] =
        std::array::from_fn(|a| PointLayout::padded_faces(grid, a, periodic, ghosts));
    for (a, layout) in faces.iter().enumerate() {
        debug_assert_eq!(layout.array_len, fluid.velocity()[a].data().len());
        debug_assert_eq!(layout.idx(0, 0, 0), fluid.velocity()[a].at(0, 0, 0));
    }
    MacLayouts {
        cells: PointLayout::cell_centres(grid, periodic),
        faces,
    }
}

/// The particles the coupling sees in one step (plain slices, one entry per particle).
#[derive(Debug, Clone, Copy)]
pub struct ParticleView<'a> {
    pub position: &'a [[f64; 3]],
    pub velocity: &'a [[f64; 3]],
    pub angular_velocity: &'a [[f64; 3]],
    pub radius: &'a [f64],
}

impl ParticleView<'_> {
    fn len(&self) -> usize {
        self.position.len()
    }

    fn validate(&self, h: f64) -> Result<()> {
        let n = self.len();
        for (name, len) in [
            ("particles.velocity", self.velocity.len()),
            ("particles.angular_velocity", self.angular_velocity.len()),
            ("particles.radius", self.radius.len()),
        ] {
            if len != n {
                return Err(Error::invalid(
                    format!("{name} length"),
                    len,
                    format!("{n} (one entry per particle position)"),
                ));
            }
        }
        for &r in self.radius {
            check_resolution(2.0 * r, h)?;
        }
        Ok(())
    }
}

/// Fixed-grid IB coupling state: per-particle coverage buffers, the previous rigid
/// motion (for the internal-fluid term) and the diagnostics of the last step.
#[derive(Debug, Clone)]
pub struct IbCoupling {
    pub layouts: MacLayouts,
    /// Gravity acting on the particles [m/s^2]: buoyancy eq 3.34 uses it.
    pub gravity: [f64; 3],
    /// Velocity the slip for Re_p is taken against (free stream; zero for quiescent fluid).
    pub far_field_velocity: [f64; 3],
    /// Imposition + projection passes per step (1 = the seed's steps 2-3 once; more
    /// passes alternate the two constraints towards a field that is both rigid inside the
    /// particles and divergence-free: multi-direct forcing, Luo et al. 2007).
    pub forcing_passes: usize,
    /// How the rigid-body velocity is imposed.
    pub forcing: ForcingScheme,
    scratch: Vec<f64>,
    coverage: Vec<ParticleCoverage>,
    /// (centre, radius) each coverage was computed for (recomputed only when it moved).
    covered_at: Vec<Option<([f64; 3], f64)>>,
    /// The shell ([`ForcingScheme`]) the coverages were computed with [m].
    covered_shell: f64,
    previous: Vec<Option<RigidMotion>>,
    exchange: Vec<MomentumExchange>,
    /// The fluid's momentum in each particle's volume before the step.
    internal_before: Vec<FluidMomentum>,
    /// The fluid's momentum in each particle's volume at the end of the last step, on that
    /// step's coverage (None: not seen yet).
    internal_after: Vec<Option<FluidMomentum>>,
    /// Diagnostics of the last step, one per particle.
    pub diagnostics: Vec<ParticleDiagnostics>,
    times: IbStageTimes,
}

/// Wall seconds spent in each stage of [`IbCoupling::step`] (seed section 3.1.4), summed
/// over the steps.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IbStageTimes {
    /// Step 1: the fluid step ignoring the particles.
    pub fluid: f64,
    /// The faces and cells each particle covers.
    pub coverage: f64,
    /// Step 2: the imposition of the rigid-body velocity.
    pub imposition: f64,
    /// Step 3: the projection restoring continuity.
    pub projection: f64,
    /// The hydrodynamic force and torque on each particle.
    pub forces: f64,
}

impl IbCoupling {
    /// A coupling on `fluid`'s grid (layouts follow its periodicity).
    pub fn new(fluid: &FluidSolver) -> Self {
        Self {
            layouts: fluid_layouts(fluid),
            gravity: [0.0; 3],
            far_field_velocity: [0.0; 3],
            forcing_passes: 1,
            forcing: ForcingScheme::default(),
            scratch: Vec::new(),
            coverage: Vec::new(),
            covered_at: Vec::new(),
            covered_shell: 0.0,
            previous: Vec::new(),
            exchange: Vec::new(),
            internal_before: Vec::new(),
            internal_after: Vec::new(),
            diagnostics: Vec::new(),
            times: IbStageTimes::default(),
        }
    }

    /// One coupled fluid step (steps 1-3) and the particle forces. Particle `i`'s
    /// hydrodynamic force is `diagnostics[i].force` (torque `.torque`); the total fluid
    /// force on it is that plus `diagnostics[i].buoyancy`.
    pub fn step(
        &mut self,
        fluid: &mut FluidSolver,
        dt: f64,
        particles: ParticleView<'_>,
    ) -> Result<StepReport> {
        if fluid.gravity().iter().any(|&g| g != 0.0) {
            return Err(Error::invalid(
                "fluid.gravity with the resolved coupling",
                format!("{:?}", fluid.gravity()),
                "[0, 0, 0]: the particles get gravity and buoyancy (eq 3.34) from IbCoupling::gravity",
            ));
        }
        particles.validate(fluid.grid().h)?;
        let n = particles.len();
        self.coverage.resize_with(n, ParticleCoverage::default);
        self.covered_at.resize(n, None);
        self.previous.resize(n, None);
        self.exchange.resize(n, MomentumExchange::default());
        self.internal_before.resize(n, FluidMomentum::default());
        self.internal_after.resize(n, None);
        self.diagnostics.resize(n, ParticleDiagnostics::default());

        // The faces and cells each particle covers (independent per particle; they depend on
        // the positions only).
        let t1 = Instant::now();
        let layouts = self.layouts;
        let shell = self.forcing.shell(layouts.cells.h);
        if self.covered_shell != shell {
            // A scheme change needs other faces listed: recompute every coverage.
            self.covered_at.iter_mut().for_each(|at| *at = None);
            self.covered_shell = shell;
        }
        let free = fluid.face_masks().free();
        self.coverage
            .par_iter_mut()
            .zip(self.covered_at.par_iter_mut())
            .enumerate()
            .for_each(|(i, (cov, at))| {
                let key = (particles.position[i], particles.radius[i]);
                if *at == Some(key) {
                    return;
                }
                *at = Some(key);
                cov.compute_faces_with_shell(
                    &layouts,
                    particles.position[i],
                    particles.radius[i],
                    shell,
                );
                for (faces, free_faces) in cov.faces.iter_mut().zip(free.iter()) {
                    // Only unknown faces: not walls, inlets, solid faces or periodic duplicates.
                    faces.points.retain(|p| free_faces[p.index]);
                }
            });
        let density = fluid.density();
        let h = fluid.grid().h;
        // the fluid's momentum in each particle's volume before the step (Kempe & Froehlich
        // 2012: d/dt of the integral over the moving volume): the last step's end value on
        // its own coverage, so the fluid and the particles together conserve momentum; at a
        // particle's first step, measured on this step's coverage
        {
            let [u, v, w] = fluid.velocity();
            let fields = [u.data(), v.data(), w.data()];
            for ((before, after), cov) in self
                .internal_before
                .iter_mut()
                .zip(&self.internal_after)
                .zip(&self.coverage)
            {
                *before = after.unwrap_or_else(|| fluid_momentum(cov, fields, density, h));
            }
        }
        let t0 = Instant::now();
        self.times.coverage += (t0 - t1).as_secs_f64();

        // Step 1: the fluid ignoring the particles.
        let report = fluid.step(dt)?;
        let t2 = Instant::now();
        self.times.fluid += (t2 - t0).as_secs_f64();

        // Step 2: the imposition (shared fields).
        self.exchange
            .iter_mut()
            .for_each(|e| *e = MomentumExchange::default());
        // Bulk velocity before the imposition (with mean-velocity forcing): what the
        // imposition and its projection take from it is put back by the next predictor.
        let forcing_axis = fluid.forcing_axis();
        let bulk_before = forcing_axis.map(|a| fluid.bulk_velocity(a));
        for _pass in 0..self.forcing_passes.max(1) {
            let pass_start = Instant::now();
            {
                let [u, v, w] = fluid.velocity_data_mut();
                for i in 0..n {
                    let motion = RigidMotion {
                        velocity: particles.velocity[i],
                        angular_velocity: particles.angular_velocity[i],
                    };
                    let fields = [&mut u[..], &mut v[..], &mut w[..]];
                    let pass = self.forcing.impose(
                        &self.coverage[i],
                        &self.layouts,
                        &motion,
                        fields,
                        density,
                        h,
                        particles.radius[i],
                        &mut self.scratch,
                    );
                    for d in 0..3 {
                        self.exchange[i].impulse[d] += pass.impulse[d];
                        self.exchange[i].angular_impulse[d] += pass.angular_impulse[d];
                    }
                }
            }
            let t3 = Instant::now();
            self.times.imposition += (t3 - pass_start).as_secs_f64();
            // Step 3: restore continuity.
            fluid.project(dt)?;
            self.times.projection += t3.elapsed().as_secs_f64();
        }
        let t4 = Instant::now();
        if let (Some(a), Some(before)) = (forcing_axis, bulk_before) {
            let after = fluid.bulk_velocity(a);
            fluid.set_mean_velocity_lead(before - after)?;
        }

        // Forces.
        for i in 0..n {
            let motion = RigidMotion {
                velocity: particles.velocity[i],
                angular_velocity: particles.angular_velocity[i],
            };
            let previous = self.previous[i].unwrap_or(motion);
            let dv: [f64; 3] = std::array::from_fn(|d| motion.velocity[d] - previous.velocity[d]);
            let dw: [f64; 3] =
                std::array::from_fn(|d| motion.angular_velocity[d] - previous.angular_velocity[d]);
            let r = particles.radius[i];
            // the change of the fluid's momentum in the particle's volume over the step; a
            // particle whose rigid motion did not change since the last step (fixed, or
            // prescribed at a constant velocity) keeps a constant interior momentum (at its
            // first step the interior may still hold fluid of another velocity: measured)
            let unchanged = self.previous[i].is_some() && dv == [0.0; 3] && dw == [0.0; 3];
            let after = {
                let [u, v, w] = fluid.velocity();
                fluid_momentum(
                    &self.coverage[i],
                    [u.data(), v.data(), w.data()],
                    density,
                    h,
                )
            };
            let internal_change = if unchanged {
                FluidMomentum::default()
            } else {
                after.minus(&self.internal_before[i])
            };
            self.internal_after[i] = Some(after);
            let (force, torque) = hydrodynamic_force(&self.exchange[i], dt, &internal_change);
            let pressure = pressure_force(&self.coverage[i], &self.layouts, fluid.pressure());
            let slip: [f64; 3] =
                std::array::from_fn(|d| self.far_field_velocity[d] - motion.velocity[d]);
            let slip_speed = (slip[0].powi(2) + slip[1].powi(2) + slip[2].powi(2)).sqrt();
            self.diagnostics[i] = ParticleDiagnostics {
                force,
                pressure_force: pressure,
                viscous_force: std::array::from_fn(|d| force[d] - pressure[d]),
                torque,
                buoyancy: buoyancy(r, density, self.gravity),
                // NaN (not an error) for a non-finite slip, as the diagnostics report it.
                reynolds: particle_reynolds(density, 2.0 * r, slip_speed, fluid.viscosity())
                    .unwrap_or(f64::NAN),
            };
            self.previous[i] = Some(motion);
        }
        self.times.forces += t4.elapsed().as_secs_f64();
        Ok(report)
    }

    /// Wall seconds per stage of the steps so far.
    pub fn times(&self) -> IbStageTimes {
        self.times
    }

    /// The rigid motion of each particle at the last step, which the next step's force
    /// takes its velocity change from (`None`: not seen yet). For checkpoints.
    pub fn previous_motions(&self) -> &[Option<RigidMotion>] {
        &self.previous
    }

    /// Restore the previous motions after a restart (as [`Self::previous_motions`] gave).
    pub fn set_previous_motions(&mut self, motions: &[Option<RigidMotion>]) {
        self.previous.clear();
        self.previous.extend_from_slice(motions);
    }

    /// The fluid's momentum in each particle's volume at the end of the last step, on that
    /// step's coverage (None: not seen yet). For checkpoints and momentum budgets.
    pub fn interior_momenta(&self) -> &[Option<FluidMomentum>] {
        &self.internal_after
    }

    /// Restore the interior momenta after a restart (as [`Self::interior_momenta`] gave).
    pub fn set_interior_momenta(&mut self, momenta: &[Option<FluidMomentum>]) {
        self.internal_after.clear();
        self.internal_after.extend_from_slice(momenta);
    }

    /// Forget the previous motions and interior momenta (e.g. after particles were removed
    /// or re-ordered).
    pub fn reset_history(&mut self) {
        self.previous.clear();
        self.covered_at.clear();
        self.internal_after.clear();
    }
}
