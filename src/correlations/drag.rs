//! Drag coefficient of a single rigid sphere, C_D(Re_p), and the drag force of seed
//! eq 1.4. Re_p is the particle Reynolds number of seed eq 1.2. (The drag of a particle
//! among others, Di Felice or Koch-Hill, is a suspension drag law of the unresolved
//! coupling: `crate::coupling::unresolved::drag`.)

use crate::error::require_positive;
use crate::{Error, Result};

/// A single-sphere drag coefficient correlation C_D(Re_p).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SingleSphereDrag {
    /// C_D = 24/Re_p (Stokes 1851; seed section 2.1.1).
    Stokes,
    /// C_D = (0.63 + 4.8/sqrt(Re_p))^2 (Dalla Valle 1948; seed eq 1.3).
    DallaValle,
    /// C_D = max(0.44, 24/Re_p (1 + 0.15 Re_p^0.687)) (Schiller & Naumann 1933, as coded
    /// in CFDEMcoupling-PUBLIC SchillerNaumannDrag.C).
    SchillerNaumann,
    /// Clift, Grace & Weber (1978) Table 5.2, subcritical ranges (Re_p < 3.38e5).
    CliftGraceWeber,
}

impl SingleSphereDrag {
    /// All laws, for sweeps in tests and reports.
    pub const ALL: [SingleSphereDrag; 4] = [
        SingleSphereDrag::Stokes,
        SingleSphereDrag::DallaValle,
        SingleSphereDrag::SchillerNaumann,
        SingleSphereDrag::CliftGraceWeber,
    ];

    /// The drag coefficient at particle Reynolds number `reynolds` (> 0).
    pub fn drag_coefficient(self, reynolds: f64) -> Result<f64> {
        match self {
            SingleSphereDrag::Stokes => stokes_drag_coefficient(reynolds),
            SingleSphereDrag::DallaValle => dalla_valle_drag_coefficient(reynolds),
            SingleSphereDrag::SchillerNaumann => schiller_naumann_drag_coefficient(reynolds),
            SingleSphereDrag::CliftGraceWeber => clift_grace_weber_drag_coefficient(reynolds),
        }
    }

    /// The largest Reynolds number the law accepts (exclusive).
    pub fn max_reynolds(self) -> f64 {
        match self {
            SingleSphereDrag::CliftGraceWeber => CLIFT_GRACE_WEBER_MAX_REYNOLDS,
            _ => f64::INFINITY,
        }
    }

    /// Short name used in reports and reference files.
    pub fn name(self) -> &'static str {
        match self {
            SingleSphereDrag::Stokes => "Stokes",
            SingleSphereDrag::DallaValle => "DallaValle",
            SingleSphereDrag::SchillerNaumann => "SchillerNaumann_CFDEM",
            SingleSphereDrag::CliftGraceWeber => "CliftGraceWeber",
        }
    }

    /// Parse a name as written by [`SingleSphereDrag::name`] (case-insensitive).
    pub fn from_name(name: &str) -> Result<Self> {
        SingleSphereDrag::ALL
            .into_iter()
            .find(|law| law.name().eq_ignore_ascii_case(name))
            .ok_or_else(|| {
                Error::invalid(
                    "drag_law",
                    name,
                    "Stokes, DallaValle, SchillerNaumann_CFDEM or CliftGraceWeber",
                )
            })
    }
}

fn require_reynolds(reynolds: f64) -> Result<f64> {
    require_positive("particle_reynolds_number", reynolds)
}

/// Stokes drag, C_D = 24/Re_p (seed section 2.1.1, valid for Re_p << 1).
pub fn stokes_drag_coefficient(reynolds: f64) -> Result<f64> {
    let reynolds = require_reynolds(reynolds)?;
    Ok(24.0 / reynolds)
}

/// Dalla Valle (1948), C_D = (0.63 + 4.8/sqrt(Re_p))^2 (seed eq 1.3).
pub fn dalla_valle_drag_coefficient(reynolds: f64) -> Result<f64> {
    let reynolds = require_reynolds(reynolds)?;
    Ok((0.63 + 4.8 / reynolds.sqrt()).powi(2))
}

/// Schiller & Naumann (1933) as coded in CFDEMcoupling-PUBLIC (SchillerNaumannDrag.C):
/// C_D = max(0.44, 24/Re_p (1 + 0.15 Re_p^0.687)). The 0.44 floor is CFDEM's (Newton regime).
pub fn schiller_naumann_drag_coefficient(reynolds: f64) -> Result<f64> {
    let reynolds = require_reynolds(reynolds)?;
    Ok((24.0 / reynolds * (1.0 + 0.15 * reynolds.powf(0.687))).max(0.44))
}

/// Upper end of the subcritical Clift-Grace-Weber ranges implemented here.
pub const CLIFT_GRACE_WEBER_MAX_REYNOLDS: f64 = 3.38e5;

/// Clift, Grace & Weber (1978) "Bubbles, Drops and Particles", Table 5.2 (as printed in
/// reference-data/isolated_sphere_cd_computed.csv for 0.01 < Re < 260; further subcritical
/// ranges as implemented in CalebBell/fluids `Clift`), with w = log10 Re_p:
/// - Re < 0.01: 3/16 + 24/Re
/// - 0.01 <= Re < 20: 24/Re (1 + 0.1315 Re^(0.82 - 0.05 w))
/// - 20 <= Re < 260: 24/Re (1 + 0.1935 Re^0.6305)
/// - 260 <= Re < 1500: 10^(1.6435 - 1.1242 w + 0.1558 w^2)
/// - 1500 <= Re < 1.2e4: 10^(-2.4571 + 2.5558 w - 0.9295 w^2 + 0.1049 w^3)
/// - 1.2e4 <= Re < 4.4e4: 10^(-1.9181 + 0.6370 w - 0.0636 w^2)
/// - 4.4e4 <= Re < 3.38e5: 10^(-4.3390 + 1.5809 w - 0.1546 w^2)
///
/// Re_p >= 3.38e5 (drag crisis) is refused.
pub fn clift_grace_weber_drag_coefficient(reynolds: f64) -> Result<f64> {
    let reynolds = require_reynolds(reynolds)?;
    let w = reynolds.log10();
    let cd = if reynolds < 0.01 {
        3.0 / 16.0 + 24.0 / reynolds
    } else if reynolds < 20.0 {
        24.0 / reynolds * (1.0 + 0.1315 * reynolds.powf(0.82 - 0.05 * w))
    } else if reynolds < 260.0 {
        24.0 / reynolds * (1.0 + 0.1935 * reynolds.powf(0.6305))
    } else if reynolds < 1500.0 {
        10f64.powf(1.6435 - 1.1242 * w + 0.1558 * w * w)
    } else if reynolds < 1.2e4 {
        10f64.powf(-2.4571 + 2.5558 * w - 0.9295 * w * w + 0.1049 * w * w * w)
    } else if reynolds < 4.4e4 {
        10f64.powf(-1.9181 + 0.6370 * w - 0.0636 * w * w)
    } else if reynolds < CLIFT_GRACE_WEBER_MAX_REYNOLDS {
        10f64.powf(-4.3390 + 1.5809 * w - 0.1546 * w * w)
    } else {
        return Err(Error::invalid(
            "particle_reynolds_number",
            reynolds,
            "(0, 3.38e5) for Clift-Grace-Weber (subcritical ranges only)",
        ));
    };
    Ok(cd)
}

/// Drag force magnitude on a sphere, F = C_D pi mu^2 Re_p^2 / (8 rho_f) (seed eq 1.4),
/// i.e. C_D (1/2) rho_f |u - v|^2 (pi d^2 / 4).
pub fn drag_force(
    drag_coefficient: f64,
    fluid_viscosity: f64,
    fluid_density: f64,
    reynolds: f64,
) -> Result<f64> {
    let drag_coefficient = require_positive("drag_coefficient", drag_coefficient)?;
    let fluid_viscosity = require_positive("fluid_viscosity", fluid_viscosity)?;
    let fluid_density = require_positive("fluid_density", fluid_density)?;
    let reynolds =
        crate::error::require_in_range("particle_reynolds_number", reynolds, 0.0, f64::INFINITY)?;
    Ok(
        drag_coefficient * std::f64::consts::PI * fluid_viscosity.powi(2) * reynolds.powi(2)
            / (8.0 * fluid_density),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stokes_limit_of_the_finite_re_laws() {
        // As Re -> 0 the Schiller-Naumann and Clift-Grace-Weber laws tend to 24/Re.
        let re = 1e-6;
        let stokes = stokes_drag_coefficient(re).unwrap();
        for law in [
            SingleSphereDrag::SchillerNaumann,
            SingleSphereDrag::CliftGraceWeber,
        ] {
            let cd = law.drag_coefficient(re).unwrap();
            assert!(
                (cd / stokes - 1.0).abs() < 1e-3,
                "{law:?}: {cd} vs {stokes}"
            );
        }
        // Dalla Valle tends to 4.8^2/Re = 23.04/Re, 4 % below Stokes (a property of eq 1.3).
        let dv = dalla_valle_drag_coefficient(re).unwrap();
        assert!((dv * re / 23.04 - 1.0).abs() < 1e-2);
    }

    #[test]
    fn hand_values() {
        // Dalla Valle at Re = 1: (0.63 + 4.8)^2 = 29.4849.
        assert!((dalla_valle_drag_coefficient(1.0).unwrap() - 29.4849).abs() < 1e-10);
        // Schiller-Naumann at Re = 1: 24 * 1.15 = 27.6; floor 0.44 at Re = 1e4.
        assert!((schiller_naumann_drag_coefficient(1.0).unwrap() - 27.6).abs() < 1e-12);
        assert_eq!(schiller_naumann_drag_coefficient(1e4).unwrap(), 0.44);
        // Drag force at Re = 1 with C_D = 24 equals Stokes' 3 pi mu d U with rho_f U d/mu = 1.
        let (mu, rho) = (1e-3, 1000.0);
        let f = drag_force(24.0, mu, rho, 1.0).unwrap();
        assert!((f - 3.0 * std::f64::consts::PI * mu * mu / rho).abs() < 1e-20);
    }

    #[test]
    fn refuses_non_positive_reynolds() {
        for law in SingleSphereDrag::ALL {
            for re in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let err = law.drag_coefficient(re).unwrap_err();
                assert!(
                    err.to_string().contains("particle_reynolds_number"),
                    "{err}"
                );
            }
        }
        assert!(clift_grace_weber_drag_coefficient(4e5).is_err());
    }

    #[test]
    fn names_round_trip() {
        for law in SingleSphereDrag::ALL {
            assert_eq!(SingleSphereDrag::from_name(law.name()).unwrap(), law);
        }
        assert!(SingleSphereDrag::from_name("Newton").is_err());
    }
}
