//! The smoothed scheme: a Gaussian kernel per particle, integrated exactly over each cell.

use super::{wrap_axis, CouplingDomain, ParticleStencils, VoidFractionKernel};
use crate::Result;

/// Default Gaussian standard deviation of the smoothed scheme, in particle diameters.
/// Chosen wide enough that a particle's own smoothed force barely moves the fluid it
/// samples: with sigma = 3 d the `terminal-velocity` benchmark's single particle stays
/// within 1 % of eqs 1.1-1.3 at x/d = 1.0-1.67, where sigma = d gives about 4-5 % (its
/// self-induced velocity). A numerical choice, documented in that benchmark's notes; also
/// the default width of the filtered drag sampling (`VelocitySampling::smoothed`).
pub const DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER: f64 = 3.0;

/// Gaussian truncation of the smoothed scheme, in standard deviations.
const SMOOTHING_CUTOFF_SIGMAS: f64 = 3.0;

/// The smoothed scheme (scene name `smoothed`): a Gaussian of standard deviation
/// `width_per_diameter * d`, integrated exactly over each cell (separable, per axis),
/// truncated at 3 standard deviations with the truncation limits entering each cell
/// continuously, and renormalised per axis (so weight that would leave a non-periodic side
/// is kept inside). Unlike CFDEM's diffusion smoothing (a filter applied to the cell field
/// after the centre/divided scheme), the kernel is applied per particle, so its weights are
/// also the interpolation and distribution weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Smoothed {
    /// Gaussian standard deviation in particle diameters.
    pub width_per_diameter: f64,
}

impl Smoothed {
    /// Refuse a non-positive or non-finite width.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_positive(
            "void_fraction.smoothed.width_per_diameter",
            self.width_per_diameter,
        )?;
        Ok(())
    }
}

impl VoidFractionKernel for Smoothed {
    #[inline]
    fn push_weights(
        &self,
        stencils: &mut ParticleStencils,
        domain: &CouplingDomain,
        x: [f64; 3],
        r: f64,
        _centre_cell: usize,
    ) {
        let sigma = self.width_per_diameter * 2.0 * r;
        push_gaussian(stencils, domain, x, sigma);
    }
}

/// Standard normal cumulative distribution.
#[inline]
fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// Separable cell-integrated Gaussian of standard deviation `sigma` [m] about `x`.
fn push_gaussian(
    stencils: &mut ParticleStencils,
    domain: &CouplingDomain,
    x: [f64; 3],
    sigma: f64,
) {
    let n = domain.cells_per_axis();
    let g = domain.grid;
    for d in 0..3 {
        let axis = &mut stencils.axis_scratch[d];
        axis.clear();
        let s = (x[d] - g.origin[d]) / g.h; // position in cell units
        let sc = sigma / g.h; // sigma in cell units
        let lo = s - SMOOTHING_CUTOFF_SIGMAS * sc;
        let hi = s + SMOOTHING_CUTOFF_SIGMAS * sc;
        let mut total = 0.0;
        for i in (lo.floor() as i64)..=(hi.floor() as i64) {
            let a = (i as f64).max(lo);
            let b = ((i + 1) as f64).min(hi);
            let w = normal_cdf((b - s) / sc) - normal_cdf((a - s) / sc);
            if w <= 0.0 {
                continue;
            }
            if let Some(c) = wrap_axis(i, n[d], domain.periodic[d]) {
                axis.push((c, w));
                total += w;
            }
        }
        if total <= 0.0 {
            // Whole kernel outside a non-periodic side: use the nearest edge cell.
            let edge = if s < 0.0 { 0 } else { n[d] - 1 };
            axis.clear();
            axis.push((edge, 1.0));
        } else {
            for e in axis.iter_mut() {
                e.1 /= total;
            }
        }
    }
    let [ax, ay, az] = &stencils.axis_scratch;
    for &(k, wz) in az {
        for &(j, wy) in ay {
            for &(i, wx) in ax {
                stencils.cell.push(g.idx(i, j, k));
                stencils.weight.push(wx * wy * wz);
            }
        }
    }
}
