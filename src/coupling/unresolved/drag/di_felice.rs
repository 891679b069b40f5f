//! Di Felice (1994) suspension drag, seed eqs 3.10-3.11 with the C_D of Dalla Valle
//! (eq 1.3), as CFDEMcoupling-PUBLIC codes it (`DiFeliceDrag.C`; formulas and sources in
//! `reference-data/difelice_chi_computed.csv`).

use super::SuspensionDrag;
use std::f64::consts::PI;

/// CFDEM's lower clamp of alpha_f in `DiFeliceDrag.C`.
pub const DIFELICE_MIN_VOID_FRACTION: f64 = 0.3;

/// The Di Felice law (scene name `difelice`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DiFelice;

impl SuspensionDrag for DiFelice {
    const NAME: &'static str = "difelice";
    const MIN_VOID_FRACTION: f64 = DIFELICE_MIN_VOID_FRACTION;

    #[inline]
    fn coefficient(d: f64, void_fraction: f64, slip_speed: f64, rho: f64, mu: f64) -> f64 {
        let eps = void_fraction.clamp(Self::MIN_VOID_FRACTION, 1.0);
        let re = d * eps * slip_speed * rho / mu;
        let chi = difelice_chi(re);
        // C_D |u-v| with C_D of eq 1.3, written so Re_p = 0 stays finite:
        // C_D |s| = (0.63 sqrt|s| + 4.8 sqrt(mu / (rho d eps)))^2
        let cd_slip = (0.63 * slip_speed.sqrt() + 4.8 * (mu / (rho * d * eps)).sqrt()).powi(2);
        // F = (1/8) C_D rho pi d^2 eps^(2-chi) |u-v| (u-v)   [CFDEM DiFeliceDrag.C; eq 3.10]
        0.125 * cd_slip * rho * PI * d * d * eps.powf(2.0 - chi)
    }
}

/// Di Felice's exponent chi(Re_p), eq 3.11: 3.7 - 0.65 exp(-(1.5 - log10 Re_p)^2 / 2)
/// (chi -> 3.7 as Re_p -> 0).
pub fn difelice_chi(re: f64) -> f64 {
    if re <= 0.0 {
        return 3.7;
    }
    3.7 - 0.65 * (-(1.5 - re.log10()).powi(2) / 2.0).exp()
}
