//! Terminal settling velocity of a single sphere in an unbounded quiescent fluid,
//! solved from seed eqs 1.1-1.3 with any [`SingleSphereDrag`] by bracketed root finding.
//!
//! The force balance (rho_s - rho_f) g pi d^3/6 = C_D rho_f v_t^2 pi d^2/8 (seed eq 1.1)
//! is written in the particle Reynolds number Re = rho_f v_t d/mu (seed eq 1.2) as
//! `Re^2 C_D(Re) = (4/3) Ar`, with the Archimedes number Ar = g d^3 (rho_s - rho_f) rho_f/mu^2.
//! `Re^2 C_D(Re)` increases with Re for every law here, so the root is unique; it is
//! found in ln Re by Brent's method on an expanding bracket (no fixed-point iteration).

use super::drag::SingleSphereDrag;
use super::roots::brent;
use crate::error::require_positive;
use crate::{Error, Result};

/// Standard gravity used by the seed's simulations and CFDEM tutorials, m/s^2.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// A sphere settling in a quiescent Newtonian fluid (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettlingSphere {
    /// Sphere diameter d, m.
    pub particle_diameter: f64,
    /// Sphere density rho_s, kg/m^3 (must exceed the fluid's).
    pub particle_density: f64,
    /// Fluid density rho_f, kg/m^3.
    pub fluid_density: f64,
    /// Dynamic viscosity mu, Pa s.
    pub fluid_viscosity: f64,
    /// Magnitude of gravity |g|, m/s^2.
    pub gravity: f64,
}

impl SettlingSphere {
    /// A sphere under standard gravity (9.81 m/s^2).
    pub fn new(
        particle_diameter: f64,
        particle_density: f64,
        fluid_density: f64,
        fluid_viscosity: f64,
    ) -> Self {
        Self {
            particle_diameter,
            particle_density,
            fluid_density,
            fluid_viscosity,
            gravity: STANDARD_GRAVITY,
        }
    }

    /// Refuse non-physical inputs (non-positive values, a sphere not denser than the fluid).
    pub fn validate(&self) -> Result<()> {
        require_positive("particle_diameter", self.particle_diameter)?;
        require_positive("particle_density", self.particle_density)?;
        require_positive("fluid_density", self.fluid_density)?;
        require_positive("fluid_viscosity", self.fluid_viscosity)?;
        require_positive("gravity", self.gravity)?;
        if self.particle_density <= self.fluid_density {
            return Err(Error::invalid(
                "particle_density",
                self.particle_density,
                format!(
                    "> fluid_density = {} (a settling sphere)",
                    self.fluid_density
                ),
            ));
        }
        Ok(())
    }

    /// Archimedes number Ar = g d^3 (rho_s - rho_f) rho_f / mu^2.
    pub fn archimedes_number(&self) -> Result<f64> {
        self.validate()?;
        Ok(self.gravity
            * self.particle_diameter.powi(3)
            * (self.particle_density - self.fluid_density)
            * self.fluid_density
            / self.fluid_viscosity.powi(2))
    }

    /// Velocity corresponding to a particle Reynolds number, v = Re mu/(rho_f d) (seed eq 1.2).
    pub fn velocity_from_reynolds(&self, reynolds: f64) -> f64 {
        reynolds * self.fluid_viscosity / (self.fluid_density * self.particle_diameter)
    }
}

/// The solved terminal state of a settling sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalSettling {
    /// Terminal settling speed v_t, m/s.
    pub velocity: f64,
    /// Particle Reynolds number at v_t (seed eq 1.2).
    pub reynolds: f64,
    /// Drag coefficient at that Reynolds number.
    pub drag_coefficient: f64,
}

/// Terminal velocity for a given drag coefficient, v_t = sqrt(4 g d (rho_s - rho_f)/(3 C_D rho_f))
/// (seed eq 1.1).
pub fn terminal_velocity_for_drag_coefficient(
    sphere: &SettlingSphere,
    drag_coefficient: f64,
) -> Result<f64> {
    sphere.validate()?;
    let drag_coefficient = require_positive("drag_coefficient", drag_coefficient)?;
    Ok((4.0
        * sphere.gravity
        * sphere.particle_diameter
        * (sphere.particle_density - sphere.fluid_density)
        / (3.0 * drag_coefficient * sphere.fluid_density))
        .sqrt())
}

/// Stokes terminal velocity v_t = (rho_s - rho_f) g d^2 / (18 mu) (eq 1.1 with C_D = 24/Re_p).
pub fn stokes_terminal_velocity(sphere: &SettlingSphere) -> Result<f64> {
    sphere.validate()?;
    Ok((sphere.particle_density - sphere.fluid_density)
        * sphere.gravity
        * sphere.particle_diameter.powi(2)
        / (18.0 * sphere.fluid_viscosity))
}

/// Solve seed eqs 1.1-1.3 for the terminal state of `sphere` with drag law `law`.
pub fn terminal_settling(
    sphere: &SettlingSphere,
    law: SingleSphereDrag,
) -> Result<TerminalSettling> {
    let target = 4.0 / 3.0 * sphere.archimedes_number()?;
    // Residual in x = ln Re, scaled to be O(1) at the root.
    let residual = |log_reynolds: f64| -> Result<f64> {
        let reynolds = log_reynolds.exp();
        Ok(reynolds * reynolds * law.drag_coefficient(reynolds)? / target - 1.0)
    };
    // Start from the Stokes estimate Re = Ar/18 and expand by decades until bracketed.
    // A drag-law refusal (e.g. Clift-Grace-Weber beyond its range) is returned, not a NaN.
    // The bracket never leaves the law's range (Clift-Grace-Weber stops at 3.38e5).
    let log_max_reynolds = (law.max_reynolds() * (1.0 - 1e-12)).ln();
    let stokes_guess = (target * 0.75 / 18.0).ln().min(log_max_reynolds);
    let mut lower = stokes_guess - 1.0;
    let mut upper = (stokes_guess + 1.0).min(log_max_reynolds);
    let decade = std::f64::consts::LN_10;
    let mut expansions = 0;
    loop {
        let (f_lower, f_upper) = (residual(lower)?, residual(upper)?);
        if f_lower <= 0.0 && f_upper >= 0.0 {
            break;
        }
        if f_lower > 0.0 {
            lower -= decade;
        }
        if f_upper < 0.0 {
            if upper >= log_max_reynolds {
                return Err(Error::invalid(
                    "particle_reynolds_number",
                    format!("> {} at terminal velocity", law.max_reynolds()),
                    format!(
                        "below {} for the {} drag law",
                        law.max_reynolds(),
                        law.name()
                    ),
                ));
            }
            upper = (upper + decade).min(log_max_reynolds);
        }
        expansions += 1;
        if expansions > 80 {
            return Err(Error::Numerical {
                context: format!("terminal settling with {}", law.name()),
                detail: format!("no bracket of Re^2 C_D = (4/3) Ar = {target} found"),
            });
        }
    }
    // Inside a valid bracket every law is defined; a NaN would stop Brent with an error.
    let log_reynolds = brent(
        |x| residual(x).unwrap_or(f64::NAN),
        lower,
        upper,
        1e-13,
        200,
    )?;
    let reynolds = log_reynolds.exp();
    let drag_coefficient = law.drag_coefficient(reynolds)?;
    Ok(TerminalSettling {
        velocity: sphere.velocity_from_reynolds(reynolds),
        reynolds,
        drag_coefficient,
    })
}

/// Terminal settling speed v_t in m/s (see [`terminal_settling`]).
pub fn terminal_velocity(sphere: &SettlingSphere, law: SingleSphereDrag) -> Result<f64> {
    terminal_settling(sphere, law).map(|t| t.velocity)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sand() -> SettlingSphere {
        SettlingSphere::new(0.5e-3, 2600.0, 1000.0, 0.003)
    }

    #[test]
    fn dalla_valle_issue_example() {
        // Issue 2: d = 0.5 mm, rho_s = 2600, rho_f = 1000, mu = 0.003 -> v_t = 0.04176 m/s, Re_p = 6.96.
        let t = terminal_settling(&sand(), SingleSphereDrag::DallaValle).unwrap();
        assert!((t.velocity / 0.04176 - 1.0).abs() < 1e-3, "{t:?}");
        assert!((t.reynolds / 6.96 - 1.0).abs() < 1e-3, "{t:?}");
        // The solution satisfies eq 1.1 with its own drag coefficient.
        let v = terminal_velocity_for_drag_coefficient(&sand(), t.drag_coefficient).unwrap();
        assert!((v / t.velocity - 1.0).abs() < 1e-10);
    }

    #[test]
    fn stokes_law_reproduces_the_closed_form() {
        let sphere = SettlingSphere::new(5e-6, 2650.0, 1000.0, 1e-3);
        let t = terminal_settling(&sphere, SingleSphereDrag::Stokes).unwrap();
        let closed = stokes_terminal_velocity(&sphere).unwrap();
        assert!((t.velocity / closed - 1.0).abs() < 1e-10);
        // Re_t ~ 1e-4: the finite-Re laws reduce to Stokes (Dalla Valle does not: 23.04/Re).
        for law in [
            SingleSphereDrag::SchillerNaumann,
            SingleSphereDrag::CliftGraceWeber,
        ] {
            let v = terminal_velocity(&sphere, law).unwrap();
            assert!((v / closed - 1.0).abs() < 2e-3, "{law:?}: {v} vs {closed}");
        }
    }

    #[test]
    fn refuses_bad_inputs() {
        let mut s = sand();
        s.particle_diameter = -1e-3;
        let err = terminal_velocity(&s, SingleSphereDrag::DallaValle).unwrap_err();
        assert!(err.to_string().contains("particle_diameter"), "{err}");
        let mut s = sand();
        s.particle_density = 900.0;
        let err = terminal_velocity(&s, SingleSphereDrag::DallaValle).unwrap_err();
        assert!(err.to_string().contains("particle_density"), "{err}");
        let mut s = sand();
        s.fluid_viscosity = 0.0;
        assert!(terminal_velocity(&s, SingleSphereDrag::DallaValle).is_err());
    }

    #[test]
    fn clift_grace_weber_out_of_range_is_an_error_not_nan() {
        // A 0.5 m steel ball in air has Re_t far beyond 3.38e5.
        let ball = SettlingSphere::new(0.5, 7800.0, 1.2, 1.8e-5);
        let err = terminal_velocity(&ball, SingleSphereDrag::CliftGraceWeber).unwrap_err();
        assert!(
            err.to_string().contains("particle_reynolds_number"),
            "{err}"
        );
    }
}
