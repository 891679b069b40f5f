//! Dimensionless numbers of the seed (eqs 1.2, 2.7, 4.2, 5.1, 5.2, 5.3).

use crate::error::require_positive;
use crate::{Error, Result};

/// Refuse a value that is not finite or is negative (speeds may be zero).
pub(crate) fn require_non_negative(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(field, value, "a finite value >= 0"))
    }
}

/// Particle Reynolds number Re_p = rho_f d |u - v| / mu (seed eq 1.2).
pub fn particle_reynolds(
    fluid_density: f64,
    particle_diameter: f64,
    slip_speed: f64,
    fluid_viscosity: f64,
) -> Result<f64> {
    let rho = require_positive("fluid_density", fluid_density)?;
    let d = require_positive("particle_diameter", particle_diameter)?;
    let slip = require_non_negative("slip_speed", slip_speed)?;
    let mu = require_positive("fluid_viscosity", fluid_viscosity)?;
    Ok(rho * slip * d / mu)
}

/// Parallel-plate Reynolds number Re_|| = 2 rho_f u_mean a / mu (seed eq 2.7), with the
/// mean velocity u_mean and the mechanical aperture a.
pub fn parallel_plate_reynolds(
    fluid_density: f64,
    mean_velocity: f64,
    mechanical_aperture: f64,
    fluid_viscosity: f64,
) -> Result<f64> {
    let rho = require_positive("fluid_density", fluid_density)?;
    let u = require_non_negative("mean_velocity", mean_velocity)?;
    let a = require_positive("mechanical_aperture", mechanical_aperture)?;
    let mu = require_positive("fluid_viscosity", fluid_viscosity)?;
    Ok(2.0 * rho * u * a / mu)
}

/// Stokes number St = (rho_s/rho_f) Re_p / 9 (seed eq 5.1).
pub fn stokes_number(
    particle_density: f64,
    fluid_density: f64,
    particle_reynolds: f64,
) -> Result<f64> {
    let rho_s = require_positive("particle_density", particle_density)?;
    let rho_f = require_positive("fluid_density", fluid_density)?;
    let re = require_non_negative("particle_reynolds_number", particle_reynolds)?;
    Ok(rho_s / rho_f * re / 9.0)
}

/// Particle (collision) Stokes number St_p = m* u_ij / (6 pi mu r*^2) (seed eq 4.2), with the
/// reduced mass m*, the relative approach speed u_ij and the reduced radius r*.
pub fn collision_stokes_number(
    reduced_mass: f64,
    approach_speed: f64,
    fluid_viscosity: f64,
    reduced_radius: f64,
) -> Result<f64> {
    let m = require_positive("reduced_mass", reduced_mass)?;
    let u = require_non_negative("approach_speed", approach_speed)?;
    let mu = require_positive("fluid_viscosity", fluid_viscosity)?;
    let r = require_positive("reduced_radius", reduced_radius)?;
    Ok(m * u / (6.0 * std::f64::consts::PI * mu * r * r))
}

/// Froude number Fr = u_inlet / sqrt(|g| d) (seed eq 5.2).
pub fn froude_number(inlet_velocity: f64, gravity: f64, particle_diameter: f64) -> Result<f64> {
    let u = require_non_negative("inlet_velocity", inlet_velocity)?;
    let g = require_positive("gravity", gravity)?;
    let d = require_positive("particle_diameter", particle_diameter)?;
    Ok(u / (g * d).sqrt())
}

/// Durand-Froude number D_r = u_inlet / sqrt(g d (G_s - 1)^0.8) (seed eq 5.3, as printed),
/// with the density ratio G_s = rho_s/rho_f > 1.
pub fn durand_froude_number(
    inlet_velocity: f64,
    gravity: f64,
    particle_diameter: f64,
    density_ratio: f64,
) -> Result<f64> {
    let u = require_non_negative("inlet_velocity", inlet_velocity)?;
    let g = require_positive("gravity", gravity)?;
    let d = require_positive("particle_diameter", particle_diameter)?;
    if !(density_ratio.is_finite() && density_ratio > 1.0) {
        return Err(Error::invalid(
            "density_ratio",
            density_ratio,
            "> 1 (particles denser than the fluid)",
        ));
    }
    Ok(u / (g * d * (density_ratio - 1.0).powf(0.8)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_values() {
        // Re_p: 1000 * 0.5e-3 * 0.04176 / 0.003 = 6.96.
        assert!((particle_reynolds(1000.0, 0.5e-3, 0.04176, 0.003).unwrap() - 6.96).abs() < 1e-12);
        // Re_||: 2 * 1000 * 0.1 * 1e-3 / 1e-3 = 200.
        assert!((parallel_plate_reynolds(1000.0, 0.1, 1e-3, 1e-3).unwrap() - 200.0).abs() < 1e-10);
        // St: 2.6 * 9 / 9 = 2.6.
        assert!((stokes_number(2600.0, 1000.0, 9.0).unwrap() - 2.6).abs() < 1e-14);
        // Fr: 0.3 / sqrt(9 * 1e-2) = 1.
        assert!((froude_number(0.3, 9.0, 1e-2).unwrap() - 1.0).abs() < 1e-14);
        // D_r with G_s = 2: (G_s - 1)^0.8 = 1, equals Fr.
        assert!((durand_froude_number(0.3, 9.0, 1e-2, 2.0).unwrap() - 1.0).abs() < 1e-14);
        // D_r with G_s = 1 + 2^(1/0.8)... (G_s - 1)^0.8 = 2 -> Fr / sqrt 2.
        let gs = 1.0 + 2f64.powf(1.25);
        assert!((durand_froude_number(0.3, 9.0, 1e-2, gs).unwrap() - 0.5f64.sqrt()).abs() < 1e-14);
        // St_p of a sphere approaching a wall: m U/(6 pi mu r^2) = rho_s U d / (9 mu).
        let (rho_s, r, u, mu): (f64, f64, f64, f64) = (2500.0, 1e-3, 0.5, 1e-3);
        let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * rho_s;
        let st = collision_stokes_number(m, u, mu, r).unwrap();
        assert!((st / (rho_s * u * 2.0 * r / (9.0 * mu)) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn refuses_bad_inputs() {
        let err = particle_reynolds(1000.0, -1e-3, 0.1, 1e-3).unwrap_err();
        assert!(err.to_string().contains("particle_diameter"), "{err}");
        assert!(particle_reynolds(1000.0, 1e-3, -0.1, 1e-3).is_err());
        assert!(durand_froude_number(0.3, 9.81, 1e-3, 0.9).is_err());
        assert!(froude_number(0.3, 0.0, 1e-3).is_err());
        assert!(stokes_number(2600.0, 0.0, 1.0).is_err());
    }
}
