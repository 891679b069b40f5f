//! Beetstra, van der Hoef & Kuipers (2007) suspension drag, as CFDEMcoupling-PFM and
//! MFIX code it (formulas and sources in `reference-data/kochhill_beetstra_F_computed.csv`).

use super::koch_hill::KOCHHILL_MIN_VOID_FRACTION;
use super::SuspensionDrag;
use crate::correlations::sphere_volume_from_diameter;

/// The Beetstra law (scene name `beetstra`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Beetstra;

impl SuspensionDrag for Beetstra {
    const NAME: &'static str = "beetstra";
    /// The Koch-Hill clamp (CFDEM's `KochHillDrag.C`), as for Koch-Hill.
    const MIN_VOID_FRACTION: f64 = KOCHHILL_MIN_VOID_FRACTION;

    #[inline]
    fn coefficient(d: f64, void_fraction: f64, slip_speed: f64, rho: f64, mu: f64) -> f64 {
        let eps = void_fraction.clamp(Self::MIN_VOID_FRACTION, 1.0);
        let re = d * eps * slip_speed * rho / mu;
        // per-particle drag 3 pi mu d eps F (u - v) = V_p 18 mu eps F / d^2 (u - v)   [Beetstra et al. 2007]
        sphere_volume_from_diameter(d) * 18.0 * mu * eps * beetstra_f(1.0 - eps, re) / (d * d)
    }
}

/// Beetstra et al. (2007) dimensionless drag F(phi, Re), Re = alpha_f rho d |u-v| / mu:
/// 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi)) + 0.413 Re/(24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343)
/// / (1 + 10^(3 phi) Re^(-(1 + 4 phi)/2)).
pub fn beetstra_f(phi: f64, re: f64) -> f64 {
    let eps = 1.0 - phi;
    let eps2 = eps * eps;
    let low = 10.0 * phi / eps2 + eps2 * (1.0 + 1.5 * phi.sqrt());
    if re <= 0.0 {
        return low;
    }
    let inertial = 0.413 * re / (24.0 * eps2)
        * (1.0 / eps + 3.0 * eps * phi + 8.4 * re.powf(-0.343))
        / (1.0 + 10f64.powf(3.0 * phi) * re.powf(-(1.0 + 4.0 * phi) / 2.0));
    low + inertial
}
