//! The projection (seed eq 3.8): `div(beta grad phi) = (rho/dt) [div(alpha u*) +
//! d(alpha)/dt]` with `beta = alpha / gamma` on faces, solved by the pressure stage,
//! then the velocity correction `u = u* - dt grad(phi) / (rho gamma)`, `p += phi`, and
//! the divergence left.
//!
//! Use: [`FluidSolver::project`] on its own after imposing velocities (the resolved
//! coupling); the step calls the same projection with d(alpha)/dt.

#![allow(clippy::needless_range_loop)] // cell loops index several arrays

use crate::fluid::momentum::fill_ghosts;
use crate::fluid::parameters::VolumeAveraging;
use crate::fluid::FluidSolver;
use crate::Result;

/// What one projection did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProjectionReport {
    pub iterations: usize,
    /// Max-norm residual of the pressure equation.
    pub residual: f64,
    /// max |div(alpha u) + d alpha/dt| over fluid cells after the projection [1/s].
    pub max_divergence: f64,
    /// The same times h / U_ref (dimensionless).
    pub max_divergence_normalised: f64,
    pub solver: &'static str,
}

impl FluidSolver {
    /// Project the current velocity onto the (volume-averaged) divergence-free space,
    /// updating the pressure (`p += phi`). For the immersed-boundary coupling: impose the
    /// particle velocities, then call this (seed 3.1.4 steps 1-3). d(alpha)/dt is not
    /// included (it belongs to the step).
    pub fn project(&mut self, dt: f64) -> Result<ProjectionReport> {
        self.validate_state(dt)?;
        self.apply_boundary_values();
        self.update_alpha_faces();
        self.project_inner(dt, false)
    }

    /// Pressure solve, velocity correction and the divergence left, with d(alpha)/dt in
    /// the right-hand side and the divergence if `with_dalpha`.
    pub(super) fn project_inner(&mut self, dt: f64, with_dalpha: bool) -> Result<ProjectionReport> {
        self.prepare_pressure_backend()?;
        self.pressure_rhs(dt, with_dalpha);
        let solve = self.solve_pressure(dt)?;
        self.correct_velocity(dt);
        let max_div = self.remaining_divergence(dt, with_dalpha);
        let h = self.grid.h;
        Ok(ProjectionReport {
            iterations: solve.report.iterations,
            residual: solve.report.residual,
            max_divergence: max_div,
            max_divergence_normalised: max_div * h / solve.u_ref,
            solver: solve.solver,
        })
    }

    /// u -= dt grad(phi) / (rho gamma) on the free faces, ghosts refreshed; p += phi.
    fn correct_velocity(&mut self, dt: f64) {
        let rho = self.density;
        let ncell = self.grid.cells();
        // correction u -= dt/(rho gamma) grad phi on free faces
        let phi = std::mem::take(&mut self.phi);
        for d in 0..3 {
            let faces = std::mem::take(&mut self.masks.free_faces[d]);
            for ff in &faces {
                let g = self.free_face_gradient(d, ff, &phi, true);
                let gamma = self.projection_gamma(d, ff.c);
                self.velocity[d].data[ff.c] -= dt / (rho * gamma) * g;
            }
            self.masks.free_faces[d] = faces;
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
        for c in 0..ncell {
            if !self.solid[c] {
                self.p[c] += phi[c];
            }
        }
        self.phi = phi;
    }

    /// max |div(alpha u) (+ d(alpha)/dt if `with_dalpha`)| over the fluid cells [1/s].
    fn remaining_divergence(&mut self, dt: f64, with_dalpha: bool) -> f64 {
        let va = self.volume_averaging != VolumeAveraging::Off;
        let ncell = self.grid.cells();
        // divergence left
        self.cell_divergence_into_scratch(va);
        let mut max_div: f64 = 0.0;
        for c in 0..ncell {
            if self.solid[c] {
                continue;
            }
            let mut dv = self.scratch[c];
            if va && with_dalpha {
                dv += (self.void_fraction[c] - self.void_fraction_previous[c]) / dt;
            }
            max_div = max_div.max(dv.abs());
        }
        max_div
    }
}
