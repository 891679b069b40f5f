//! Particle-to-cell kernels (void-fraction schemes): which cells a particle's volume (and
//! force) goes to, with which weights. One [`ParticleStencils`] built per coupling step
//! serves the void fraction, the interpolation of cell fields to the particle and the
//! distribution of the particle force back to the cells, so the three use the same weights
//! (action = reaction, seed section 3.1.3, eqs 3.22-3.23).
//!
//! Every particle's weights sum to one, so each scheme conserves the total particle volume
//! to round-off; periodic axes wrap, and on a non-periodic axis weight that would fall
//! outside the grid stays inside (see each scheme).
//!
//! The schemes are one file each ([`centre`], [`divided`], [`smoothed`]), each implementing
//! [`VoidFractionKernel`]; [`VoidFractionScheme`] is their one list (what a scene names in
//! `coupling.void_fraction`, and the one `match` in [`ParticleStencils::build`] that picks
//! the scheme's kernel before the particle loop, so the loop is static). To add a scheme:
//! copy `centre.rs`, implement [`VoidFractionKernel`], declare the module below and add the
//! variant with its name and its arm in `build`, all in this file.

pub mod centre;
pub mod divided;
pub mod smoothed;

pub use centre::Centre;
pub use divided::Divided;
pub use smoothed::{Smoothed, DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER};

use crate::correlations::sphere_volume;
use crate::coupling::named::{serde_by_name, ByName};
use crate::fluid::Grid;
use crate::{Error, Result};

/// How a particle's volume is spread over the fluid cells (seed section 3.1.3,
/// CFDEMcoupling's `voidFractionModel`s): the list of the schemes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VoidFractionScheme {
    /// The whole particle volume in the cell of its centre ([`Centre`], `centre`).
    Centre,
    /// 29 satellite points of equal volume ([`Divided`], `divided`).
    Divided,
    /// A cell-integrated Gaussian of standard deviation `width_per_diameter * d`
    /// ([`Smoothed`], `smoothed`).
    Smoothed { width_per_diameter: f64 },
}

/// A void-fraction scheme: the cell weights of one particle.
pub trait VoidFractionKernel {
    /// Append the (cell, weight) entries of a particle of radius `r` [m] at `x` [m] to the
    /// current row of `stencils` (weights summing to one). `centre_cell` is the cell of the
    /// centre, clamped to the edge cell on a non-periodic side.
    fn push_weights(
        &self,
        stencils: &mut ParticleStencils,
        domain: &CouplingDomain,
        x: [f64; 3],
        r: f64,
        centre_cell: usize,
    );
}

impl VoidFractionScheme {
    /// Every scheme (the smoothed one with its default width), in list order.
    pub const ALL: [VoidFractionScheme; 3] = [
        VoidFractionScheme::Centre,
        VoidFractionScheme::Divided,
        VoidFractionScheme::smoothed(),
    ];

    /// The smoothed scheme with the default width
    /// ([`DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER`] particle diameters).
    pub const fn smoothed() -> Self {
        VoidFractionScheme::Smoothed {
            width_per_diameter: DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER,
        }
    }

    /// Short name used in benchmark case labels: `centre`, `divided`, `smoothed`.
    pub fn label(&self) -> &'static str {
        match self {
            VoidFractionScheme::Centre => "centre",
            VoidFractionScheme::Divided => "divided",
            VoidFractionScheme::Smoothed { .. } => "smoothed",
        }
    }

    /// Refuse a non-positive or non-finite smoothing width.
    pub fn validate(&self) -> Result<()> {
        if let VoidFractionScheme::Smoothed { width_per_diameter } = *self {
            Smoothed { width_per_diameter }.validate()?;
        }
        Ok(())
    }
}

impl ByName for VoidFractionScheme {
    const NAMES: &'static [&'static str] = &["centre", "divided", "smoothed"];

    fn name(&self) -> &'static str {
        self.label()
    }

    /// `smoothed` with the default width.
    fn from_name(name: &str) -> Option<Self> {
        VoidFractionScheme::ALL
            .into_iter()
            .find(|scheme| scheme.label() == name)
    }
}

serde_by_name!(VoidFractionScheme);

/// The grid a coupling works on and which of its axes are periodic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingDomain {
    pub grid: Grid,
    /// `periodic[d]`: axis d wraps (cell nx-1 neighbours cell 0).
    pub periodic: [bool; 3],
}

impl CouplingDomain {
    pub fn new(grid: Grid, periodic: [bool; 3]) -> Self {
        Self { grid, periodic }
    }

    fn cells_per_axis(&self) -> [usize; 3] {
        [self.grid.nx, self.grid.ny, self.grid.nz]
    }
}

/// Map a cell coordinate `i` on an axis of `n` cells to a cell index: wrap when
/// periodic, `None` outside a non-periodic axis.
#[inline]
fn wrap_axis(i: i64, n: usize, periodic: bool) -> Option<usize> {
    let n = n as i64;
    if (0..n).contains(&i) {
        Some(i as usize)
    } else if periodic {
        Some(i.rem_euclid(n) as usize)
    } else {
        None
    }
}

/// Per-particle cell weights (compressed rows: particle p owns entries
/// `start[p]..start[p+1]`). Build once per coupling step with [`ParticleStencils::build`];
/// the buffers are reused, so no allocation happens once they have grown.
#[derive(Debug, Clone, Default)]
pub struct ParticleStencils {
    start: Vec<usize>,
    cell: Vec<usize>,
    weight: Vec<f64>,
    axis_scratch: [Vec<(usize, f64)>; 3],
}

impl ParticleStencils {
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles the stencils were built for.
    pub fn particles(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// The (cell, weight) pairs of particle `p`; the weights sum to one.
    pub fn of(&self, p: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.start[p]..self.start[p + 1];
        self.cell[range.clone()]
            .iter()
            .copied()
            .zip(self.weight[range].iter().copied())
    }

    /// Build the stencils of all particles for `scheme`. Refuses non-finite
    /// positions, non-positive radii and mismatched lengths.
    pub fn build(
        &mut self,
        domain: &CouplingDomain,
        scheme: &VoidFractionScheme,
        positions: &[[f64; 3]],
        radii: &[f64],
    ) -> Result<()> {
        scheme.validate()?;
        match *scheme {
            VoidFractionScheme::Centre => self.build_with(&Centre, domain, positions, radii),
            VoidFractionScheme::Divided => {
                self.build_with(&Divided::new(), domain, positions, radii)
            }
            VoidFractionScheme::Smoothed { width_per_diameter } => {
                self.build_with(&Smoothed { width_per_diameter }, domain, positions, radii)
            }
        }
    }

    /// [`Self::build`] with one scheme's kernel (monomorphised: no dispatch per particle).
    fn build_with<K: VoidFractionKernel>(
        &mut self,
        kernel: &K,
        domain: &CouplingDomain,
        positions: &[[f64; 3]],
        radii: &[f64],
    ) -> Result<()> {
        if positions.len() != radii.len() {
            return Err(Error::invalid(
                "particles.radius (length)",
                radii.len(),
                format!("the number of positions ({})", positions.len()),
            ));
        }
        self.start.clear();
        self.cell.clear();
        self.weight.clear();
        self.start.push(0);
        for (p, (x, &r)) in positions.iter().zip(radii).enumerate() {
            if x.iter().any(|c| !c.is_finite()) {
                return Err(Error::Fault(format!(
                    "particle {p} has a non-finite position {x:?}"
                )));
            }
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::invalid(
                    format!("particles.radius[{p}]"),
                    r,
                    "a finite value > 0",
                ));
            }
            let centre_cell = self.point_cell_clamped(domain, *x);
            kernel.push_weights(self, domain, *x, r, centre_cell);
            self.start.push(self.cell.len());
        }
        Ok(())
    }

    /// The cell of a point, wrapping periodic axes; `None` outside a non-periodic side.
    fn point_cell(&self, domain: &CouplingDomain, x: [f64; 3]) -> Option<usize> {
        let n = domain.cells_per_axis();
        let g = &domain.grid;
        let mut c = [0usize; 3];
        for d in 0..3 {
            let s = ((x[d] - g.origin[d]) / g.h).floor() as i64;
            c[d] = wrap_axis(s, n[d], domain.periodic[d])?;
        }
        Some(g.idx(c[0], c[1], c[2]))
    }

    /// The cell of a point, wrapping periodic axes and clamping to the edge cell
    /// on a non-periodic side.
    fn point_cell_clamped(&self, domain: &CouplingDomain, x: [f64; 3]) -> usize {
        let n = domain.cells_per_axis();
        let g = &domain.grid;
        let mut c = [0usize; 3];
        for d in 0..3 {
            let s = ((x[d] - g.origin[d]) / g.h).floor() as i64;
            c[d] =
                wrap_axis(s, n[d], domain.periodic[d]).unwrap_or(if s < 0 { 0 } else { n[d] - 1 });
        }
        g.idx(c[0], c[1], c[2])
    }

    /// Solid volume per cell [m^3] added into `solid_volume` (length = cells).
    pub fn accumulate_volume(&self, volumes: &[f64], solid_volume: &mut [f64]) {
        for (p, &v) in volumes.iter().enumerate().take(self.particles()) {
            for (c, w) in self.of(p) {
                solid_volume[c] += v * w;
            }
        }
    }

    /// Void fraction alpha_f = 1 - (solid volume in the cell) / V_c per cell
    /// (seed section 3.1.3: alpha_f = 1 - C). `radii` as given to [`build`](Self::build).
    /// Not clamped: a cell over-filled by a coarse scheme reports alpha_f < 0
    /// (the drag laws clamp as CFDEM does, see [`super::drag`]).
    pub fn void_fraction(&self, grid: &Grid, radii: &[f64], void_fraction: &mut [f64]) {
        void_fraction.fill(0.0);
        for (p, &r) in radii.iter().enumerate().take(self.particles()) {
            let volume = sphere_volume(r);
            for (c, w) in self.of(p) {
                void_fraction[c] += volume * w;
            }
        }
        let inv_cell = 1.0 / grid.cell_volume();
        for a in void_fraction.iter_mut() {
            *a = 1.0 - *a * inv_cell;
        }
    }

    /// Kernel-weighted average of a cell field at particle `p` (the adjoint of
    /// [`distribute`](Self::distribute)).
    #[inline]
    pub fn interpolate(&self, field: &[f64], p: usize) -> f64 {
        self.of(p).map(|(c, w)| w * field[c]).sum()
    }

    /// Kernel-weighted average of a three-component cell field at particle `p`.
    #[inline]
    pub fn interpolate_vector(&self, field: [&[f64]; 3], p: usize) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (c, w) in self.of(p) {
            for d in 0..3 {
                out[d] += w * field[d][c];
            }
        }
        out
    }

    /// Add `scale * f_p * w_pc / V_c` to the cell force density `density` [N/m^3]
    /// for every particle force `f_p` [N]. With `scale = -1` this writes the reaction
    /// of forces on particles onto the fluid; the sum over cells times V_c equals
    /// `scale` times the sum of the forces to round-off (weights sum to one).
    pub fn distribute(
        &self,
        grid: &Grid,
        forces: &[[f64; 3]],
        scale: f64,
        density: &mut [Vec<f64>; 3],
    ) {
        let factor = scale / grid.cell_volume();
        for (p, f) in forces.iter().enumerate().take(self.particles()) {
            for (c, w) in self.of(p) {
                let a = factor * w;
                density[0][c] += a * f[0];
                density[1][c] += a * f[1];
                density[2][c] += a * f[2];
            }
        }
    }
}

/// Trilinear interpolation of a cell-centred field to a point (an alternative to
/// the kernel average for smooth fields). Periodic axes wrap; on a non-periodic
/// axis the field is held constant over the half cell next to the side.
pub fn trilinear(domain: &CouplingDomain, field: &[f64], x: [f64; 3]) -> f64 {
    let n = domain.cells_per_axis();
    let g = &domain.grid;
    let mut lo = [0usize; 3];
    let mut hi = [0usize; 3];
    let mut t = [0.0; 3];
    for d in 0..3 {
        let s = (x[d] - g.origin[d]) / g.h - 0.5;
        let i0 = s.floor();
        let frac = s - i0;
        let i0 = i0 as i64;
        if domain.periodic[d] {
            lo[d] = i0.rem_euclid(n[d] as i64) as usize;
            hi[d] = (i0 + 1).rem_euclid(n[d] as i64) as usize;
            t[d] = frac;
        } else {
            let clamp = |i: i64| i.clamp(0, n[d] as i64 - 1) as usize;
            lo[d] = clamp(i0);
            hi[d] = clamp(i0 + 1);
            t[d] = if lo[d] == hi[d] { 0.0 } else { frac };
        }
    }
    let mut value = 0.0;
    for (kk, wz) in [(lo[2], 1.0 - t[2]), (hi[2], t[2])] {
        for (jj, wy) in [(lo[1], 1.0 - t[1]), (hi[1], t[1])] {
            for (ii, wx) in [(lo[0], 1.0 - t[0]), (hi[0], t[0])] {
                value += wx * wy * wz * field[g.idx(ii, jj, kk)];
            }
        }
    }
    value
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain(periodic: [bool; 3]) -> CouplingDomain {
        CouplingDomain::new(Grid::new(6, 5, 4, 1e-3, [0.0; 3]).unwrap(), periodic)
    }

    fn total_solid(dom: &CouplingDomain, alpha: &[f64]) -> f64 {
        alpha
            .iter()
            .map(|a| (1.0 - a) * dom.grid.cell_volume())
            .sum()
    }

    #[test]
    fn every_scheme_conserves_volume_near_edges_and_wraps() {
        let positions = [[0.1e-3, 4.9e-3, 2.0e-3], [5.95e-3, 0.02e-3, 3.99e-3]];
        let radii = [0.4e-3, 0.25e-3];
        let exact: f64 = radii.iter().map(|&r| sphere_volume(r)).sum();
        for periodic in [[false; 3], [true; 3], [true, false, true]] {
            let dom = domain(periodic);
            for scheme in [
                VoidFractionScheme::Centre,
                VoidFractionScheme::Divided,
                VoidFractionScheme::smoothed(),
            ] {
                let mut st = ParticleStencils::new();
                st.build(&dom, &scheme, &positions, &radii).unwrap();
                let mut alpha = vec![0.0; dom.grid.cells()];
                st.void_fraction(&dom.grid, &radii, &mut alpha);
                let got = total_solid(&dom, &alpha);
                assert!(
                    ((got - exact) / exact).abs() < 1e-12,
                    "{scheme:?} {periodic:?}: {got} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn smoothed_kernel_is_centred_with_the_requested_width() {
        let g = Grid::new(80, 80, 80, 0.1e-3, [0.0; 3]).unwrap();
        let dom = CouplingDomain::new(g, [true; 3]);
        let x = [4.03e-3, 3.97e-3, 4.0e-3];
        let r = 0.1e-3;
        let mut st = ParticleStencils::new();
        st.build(&dom, &VoidFractionScheme::smoothed(), &[x], &[r])
            .unwrap();
        let (mut m, mut var) = (0.0, 0.0);
        for (c, w) in st.of(0) {
            let i = c % 80;
            let xc = (i as f64 + 0.5) * 0.1e-3;
            m += w * xc;
            var += w * (xc - x[0]).powi(2);
        }
        assert!((m - x[0]).abs() < 1e-3 * 0.1e-3, "{m}");
        let sigma = 2.0 * r * DEFAULT_SMOOTHING_WIDTH_PER_DIAMETER;
        // cell-integrated Gaussian truncated at 3 sigma: variance ~ 0.9733 sigma^2 + h^2/12
        let expect = 0.9733 * sigma * sigma + 0.1e-3f64.powi(2) / 12.0;
        assert!((var / expect - 1.0).abs() < 0.01, "{var} vs {expect}");
    }

    #[test]
    fn smoothed_weights_move_continuously() {
        let g = Grid::new(10, 10, 10, 0.5e-3, [0.0; 3]).unwrap();
        let dom = CouplingDomain::new(g, [false, true, false]);
        let r = 0.25e-3;
        let mut a = vec![0.0; g.cells()];
        let mut b = vec![0.0; g.cells()];
        let mut st = ParticleStencils::new();
        for step in 0..200 {
            let x = [0.2e-3 + step as f64 * 2.3e-5, 2.5e-3, 1.0e-3];
            let y = [x[0] + 1e-9, x[1], x[2]];
            st.build(&dom, &VoidFractionScheme::smoothed(), &[x], &[r])
                .unwrap();
            st.void_fraction(&g, &[r], &mut a);
            st.build(&dom, &VoidFractionScheme::smoothed(), &[y], &[r])
                .unwrap();
            st.void_fraction(&g, &[r], &mut b);
            let jump = a
                .iter()
                .zip(&b)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            assert!(jump < 1e-5, "jump {jump} at {x:?}");
        }
    }

    #[test]
    fn trilinear_reproduces_linear_fields_inside() {
        let g = Grid::new(6, 5, 4, 1e-3, [0.0; 3]).unwrap();
        let dom = CouplingDomain::new(g, [false; 3]);
        let mut f = vec![0.0; g.cells()];
        for k in 0..4 {
            for j in 0..5 {
                for i in 0..6 {
                    let c = g.cell_centre(i, j, k);
                    f[g.idx(i, j, k)] = 2.0 * c[0] - c[1] + 0.5 * c[2];
                }
            }
        }
        let x = [2.3e-3, 3.1e-3, 1.7e-3];
        let v = trilinear(&dom, &f, x);
        assert!((v - (2.0 * x[0] - x[1] + 0.5 * x[2])).abs() < 1e-15);
    }

    #[test]
    fn bad_input_is_refused() {
        let dom = domain([false; 3]);
        let mut st = ParticleStencils::new();
        let scheme = VoidFractionScheme::Smoothed {
            width_per_diameter: -1.0,
        };
        assert!(st.build(&dom, &scheme, &[[0.0; 3]], &[1e-4]).is_err());
        let e = st
            .build(&dom, &VoidFractionScheme::Centre, &[[0.0; 3]], &[0.0])
            .unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        assert!(st
            .build(&dom, &VoidFractionScheme::Centre, &[[f64::NAN; 3]], &[1e-4])
            .is_err());
    }
}
