//! The fractional step (Kim & Moin 1985 style, incremental pressure), one file per
//! stage:
//!
//! 1. [`predictor`]: `u* = u^n + dt [ -AB2(div(uu)) + nu/gamma lap(u) (explicit AB2 or
//!    theta-implicit) - grad p^n / (rho gamma) + g + S / (rho alpha) + G e_forcing ]`,
//! 2. [`boundary`]: mean-velocity forcing, a uniform correction holding the bulk
//!    velocity (OpenFOAM's meanVelocityForce), accumulated into the forcing
//!    acceleration G,
//! 3. [`pressure`] and [`projection`]: `div(beta grad phi) = (rho/dt) [div(alpha u*) +
//!    d(alpha)/dt]` with `beta = alpha / gamma` on faces, `u = u* - dt grad(phi) /
//!    (rho gamma)`, `p += phi`;
//!
//! and [`time_step`] for the stable dt (eq 3.9).
//!
//! Volume averaging (seed eqs 3.17-3.19): with continuity eq 3.17 the conservative
//! momentum equation divided by `rho alpha` is the advective form
//! `du/dt + u.grad u = ...`; Model A (eq 3.18): `gamma = 1`, so pressure and viscous
//! terms are plain and the source is `S/(rho alpha)`; Model B (eq 3.19): `gamma = alpha`,
//! i.e. `-grad p/(rho alpha) + nu lap(u)/alpha + S/(rho alpha)`. Gravity `rho alpha g`
//! becomes `g` in both. `Off` is eqs 3.7-3.8 (alpha ignored). Advection uses
//! `div(uu) - u div(u)` (the advective form) when volume averaging is on.
//!
//! Use: [`FluidSolver::step`] with a dt within the CFL bar, or
//! [`FluidSolver::step_adaptive`].

pub mod boundary;
pub mod predictor;
pub mod pressure;
pub mod projection;
pub mod time_step;

pub use projection::ProjectionReport;

use crate::fluid::parameters::{ViscousScheme, VolumeAveraging, EXPLICIT_VISCOUS_LIMIT};
use crate::fluid::FluidSolver;
use crate::{Error, Result};

/// What one time step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    pub dt: f64,
    /// Courant number of the step (sum of the max velocity components x dt / h).
    pub cfl: f64,
    pub projection: ProjectionReport,
    /// CG iterations of the implicit viscous solve (summed over components; 0 if explicit).
    pub viscous_iterations: usize,
    /// Mean-velocity forcing acceleration after the step [m/s^2].
    pub forcing_acceleration: f64,
}

impl FluidSolver {
    /// The automatic step [s]: `stable_dt(numerics.cfl)`; with the `Auto` viscous scheme
    /// shortened to the explicit viscous limit if that is at least half the CFL step (an
    /// explicit step costs far less than an implicit one). Not finite for a fluid at rest
    /// with no forcing.
    pub fn adaptive_dt(&self) -> f64 {
        let mut dt = self.stable_dt(self.numerics.cfl);
        let nu = self.viscosity / self.density;
        if self.numerics.viscous_scheme == ViscousScheme::Auto && nu > 0.0 {
            let h = self.grid.h;
            let dt_visc = EXPLICIT_VISCOUS_LIMIT * h * h * self.min_gamma() / nu;
            if dt_visc < dt && dt_visc >= 0.5 * dt {
                dt = dt_visc;
            }
        }
        dt
    }

    /// One step of [`Self::adaptive_dt`].
    pub fn step_adaptive(&mut self) -> Result<StepReport> {
        let dt = self.adaptive_dt();
        if !dt.is_finite() {
            return Err(Error::invalid(
                "dt (adaptive)",
                dt,
                "a finite step: the fluid is at rest with no forcing; give a fixed dt",
            ));
        }
        self.step(dt)
    }

    /// One fractional step of `dt` [s]; refused if dt breaks the CFL bar `numerics.cfl`.
    pub fn step(&mut self, dt: f64) -> Result<StepReport> {
        self.validate_state(dt)?;
        self.check_cfl(dt)?;
        self.refresh_ghosts();
        self.update_alpha_faces();
        let theta = self.viscous_theta(dt);
        let explicit_visc = theta == 0.0;
        self.advection_terms(explicit_visc);
        self.predictor_rhs(dt, theta);
        let viscous_iterations = self.implicit_viscous(dt, theta)?;
        self.apply_mean_velocity_forcing(dt);
        self.take_predicted_velocity();
        let projection = self.project_inner(dt, true)?;
        self.end_step(dt, explicit_visc);
        Ok(StepReport {
            dt,
            cfl: dt * self.velocity_scale() / self.grid.h,
            projection,
            viscous_iterations,
            forcing_acceleration: self.forcing_acceleration,
        })
    }

    /// Refuse a dt above the CFL bar `numerics.cfl` (eq 3.9) at the current velocity.
    fn check_cfl(&self, dt: f64) -> Result<()> {
        let limit = self.stable_dt(self.numerics.cfl);
        if dt > limit * (1.0 + 1e-9) {
            return Err(Error::invalid(
                "dt",
                dt,
                format!(
                    "<= {limit:.6e} s: the CFL bound u dt / h <= {} (eq 3.9) at the current velocity",
                    self.numerics.cfl
                ),
            ));
        }
        Ok(())
    }

    /// Keep this step's advection term and alpha_f as the history of the next one and
    /// advance the clock.
    fn end_step(&mut self, dt: f64, explicit_visc: bool) {
        std::mem::swap(&mut self.adv, &mut self.adv_prev);
        self.history = Some((dt, explicit_visc));
        self.void_fraction_previous
            .copy_from_slice(&self.void_fraction);
        self.time += dt;
        self.steps += 1;
    }

    fn validate_state(&self, dt: f64) -> Result<()> {
        crate::error::require_positive("fluid.density", self.density)?;
        if !(self.viscosity.is_finite() && self.viscosity >= 0.0) {
            return Err(Error::invalid(
                "fluid.viscosity",
                self.viscosity,
                "a finite value >= 0 Pa s",
            ));
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::invalid(
                "fluid.gravity",
                format!("{:?}", self.gravity),
                "finite",
            ));
        }
        if !(self.numerics.cfl > 0.0 && self.numerics.cfl <= 1.0) {
            return Err(Error::invalid(
                "numerics.cfl",
                self.numerics.cfl,
                "(0, 1] (eq 3.9)",
            ));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("dt", dt, "a finite value > 0 s"));
        }
        let n = self.grid.cells();
        if self.void_fraction.len() != n
            || self.void_fraction_previous.len() != n
            || self.momentum_source.iter().any(|m| m.len() != n)
            || self.drag_coefficient.len() != n
        {
            return Err(Error::invalid(
                "fluid coupling fields length",
                "mismatch",
                format!("{n} cells"),
            ));
        }
        if self.volume_averaging != VolumeAveraging::Off {
            if let Some(a) = self
                .void_fraction
                .iter()
                .chain(&self.void_fraction_previous)
                .find(|a| !(**a > 0.0 && **a <= 1.0))
            {
                return Err(Error::invalid("fluid.void_fraction", a, "(0, 1]"));
            }
        }
        if self
            .momentum_source
            .iter()
            .flatten()
            .any(|v| !v.is_finite())
        {
            return Err(Error::invalid(
                "fluid.momentum_source",
                "non-finite",
                "finite [N/m^3]",
            ));
        }
        if let Some(k) = self
            .drag_coefficient
            .iter()
            .find(|k| !(k.is_finite() && **k >= 0.0))
        {
            return Err(Error::invalid(
                "fluid.drag_coefficient",
                k,
                "finite and >= 0 [kg/(m^3 s)]",
            ));
        }
        Ok(())
    }
}
