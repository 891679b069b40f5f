//! The divided scheme (after CFDEMcoupling's `divided` void-fraction model): the particle
//! volume split over 29 satellite points of equal volume.

use super::{CouplingDomain, ParticleStencils, VoidFractionKernel};

/// The divided scheme (scene name `divided`): one centre point and two shells of 14
/// points (the 6 axis and 8 cube-diagonal directions), as in CFDEM's `divided` model.
/// Deviation from CFDEM: the shell radii are the volume medians of the three equal-volume
/// regions (R (8/29)^(1/3) and R (22/29)^(1/3)); CFDEM's exact offsets were not checked.
/// A satellite outside a non-periodic side counts in the cell of the centre.
#[derive(Debug, Clone, PartialEq)]
pub struct Divided {
    offsets: [[f64; 3]; 29],
}

impl Divided {
    /// The scheme with its satellite offsets computed once.
    pub fn new() -> Self {
        Self {
            offsets: divided_offsets(),
        }
    }
}

impl Default for Divided {
    fn default() -> Self {
        Self::new()
    }
}

impl VoidFractionKernel for Divided {
    #[inline]
    fn push_weights(
        &self,
        stencils: &mut ParticleStencils,
        domain: &CouplingDomain,
        x: [f64; 3],
        r: f64,
        centre_cell: usize,
    ) {
        let offsets = &self.offsets;
        let w = 1.0 / offsets.len() as f64;
        let first = stencils.cell.len();
        for off in offsets {
            let point = [x[0] + r * off[0], x[1] + r * off[1], x[2] + r * off[2]];
            let c = stencils.point_cell(domain, point).unwrap_or(centre_cell);
            // merge satellites that share a cell (fewer entries to interpolate over)
            match stencils.cell[first..].iter().position(|&e| e == c) {
                Some(k) => stencils.weight[first + k] += w,
                None => {
                    stencils.cell.push(c);
                    stencils.weight.push(w);
                }
            }
        }
    }
}

/// Satellite points of the divided scheme as offsets in units of the radius.
fn divided_offsets() -> [[f64; 3]; 29] {
    let s = 1.0 / 3f64.sqrt();
    let directions: [[f64; 3]; 14] = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [s, s, s],
        [s, s, -s],
        [s, -s, s],
        [s, -s, -s],
        [-s, s, s],
        [-s, s, -s],
        [-s, -s, s],
        [-s, -s, -s],
    ];
    // Volume-median radii of the shells (8/29)^(1/3) and (22/29)^(1/3), see [`Divided`].
    let inner = (8.0f64 / 29.0).cbrt();
    let outer = (22.0f64 / 29.0).cbrt();
    let mut out = [[0.0; 3]; 29];
    for (k, dir) in directions.iter().enumerate() {
        for d in 0..3 {
            out[1 + k][d] = inner * dir[d];
            out[15 + k][d] = outer * dir[d];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn divided_points_have_the_sphere_centroid_and_spread() {
        let off = divided_offsets();
        let mut mean = [0.0; 3];
        let mut second = 0.0;
        for o in &off {
            for d in 0..3 {
                mean[d] += o[d] / 29.0;
            }
            second += (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) / 29.0;
        }
        assert!(mean.iter().all(|m| m.abs() < 1e-15));
        // A uniform ball has <r^2> = 3/5 R^2; the 29 points approximate it within 5 %.
        assert!((second - 0.6).abs() < 0.03, "{second}");
    }
}
