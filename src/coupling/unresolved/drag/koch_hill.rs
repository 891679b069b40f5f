//! Koch & Hill (2001) suspension drag, seed eqs 3.12-3.16, as CFDEMcoupling-PUBLIC codes
//! it (`KochHillDrag.C`, with the 1/2 on F3; formulas and sources in
//! `reference-data/kochhill_beetstra_F_computed.csv`).

use super::SuspensionDrag;
use crate::correlations::sphere_volume_from_diameter;

/// CFDEM's lower clamp of alpha_f in `KochHillDrag.C` (also used for Beetstra here).
pub const KOCHHILL_MIN_VOID_FRACTION: f64 = 0.4;

/// The Koch-Hill law (scene name `kochhill`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KochHill;

impl SuspensionDrag for KochHill {
    const NAME: &'static str = "kochhill";
    const MIN_VOID_FRACTION: f64 = KOCHHILL_MIN_VOID_FRACTION;

    #[inline]
    fn coefficient(d: f64, void_fraction: f64, slip_speed: f64, rho: f64, mu: f64) -> f64 {
        let eps = void_fraction.clamp(Self::MIN_VOID_FRACTION, 1.0);
        let re = d * eps * slip_speed * rho / mu;
        // beta = 18 mu eps F / d^2, drag = V_p beta (u - v)   [CFDEM KochHillDrag.C; eqs 3.12-3.13]
        sphere_volume_from_diameter(d) * 18.0 * mu * eps * kochhill_f(1.0 - eps, re) / (d * d)
    }
}

/// Koch-Hill F0(phi), eqs 3.14-3.15 with CFDEM's constants (16.14, 8.16);
/// phi = 1 - alpha_f is the solid fraction. F0(0) = 1 (phi ln phi -> 0).
pub fn kochhill_f0(phi: f64) -> f64 {
    if phi < 0.4 {
        let phi_ln_phi = if phi > 0.0 { phi * phi.ln() } else { 0.0 };
        (1.0 + 3.0 * (phi / 2.0).sqrt() + 135.0 / 64.0 * phi_ln_phi + 16.14 * phi)
            / (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi)
    } else {
        10.0 * phi / (1.0 - phi).powi(3)
    }
}

/// Koch-Hill F3(phi), eq 3.16: 0.0673 + 0.212 phi + 0.0232 / (1 - phi)^5.
pub fn kochhill_f3(phi: f64) -> f64 {
    0.0673 + 0.212 * phi + 0.0232 / (1.0 - phi).powi(5)
}

/// CFDEM's Koch-Hill F = alpha_f (F0 + F3 Re_p / 2), eq 3.13 (the 1/2 because
/// Koch & Hill's Re is radius-based; van Buijtenen et al. 2011).
pub fn kochhill_f(phi: f64, re: f64) -> f64 {
    (1.0 - phi) * (kochhill_f0(phi) + 0.5 * kochhill_f3(phi) * re)
}
