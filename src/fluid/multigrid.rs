//! Cell-centred geometric multigrid for `A phi = b`, `A = -div(beta grad)`, used
//! as the preconditioner of a flexible conjugate-gradient solve (O(N) work per
//! iteration, iteration count independent of N).
//!
//! The operator is defined by one coefficient `beta` per cell face (zero on faces
//! that are closed: solid-cell faces and Neumann boundaries). Periodic axes wrap;
//! a non-periodic boundary face with `beta > 0` is a homogeneous Dirichlet face
//! (ghost value `-phi`, i.e. phi = 0 on the face), as for an outlet or a fixed
//! pressure. Cells whose every face is closed (solid cells) are inactive (phi = 0).
//!
//! Hierarchy: an axis is coarsened by 2 while its count is even and >= 4
//! (semi-coarsening otherwise). A coarse face coefficient is the mean of the fine
//! faces lying on it, so every fine connection survives on the coarse level and
//! coarsening never creates a floating (singular) island of cells. Smoother: red-black
//! Gauss-Seidel, V(2,2), forward colour order before the coarse correction and
//! the exact reverse after it (a symmetric preconditioner). Restriction averages
//! the 8 (or fewer) children, prolongation is piecewise constant. Coarsest level: a
//! direct sparse Cholesky solve ([`super::coarse_direct`]), factorised once when the
//! coefficients are set; on a singular problem (no Dirichlet face) one cell is pinned
//! and the mean removed. Where the coarsest level is larger than
//! [`DIRECT_COARSE_MAX_CELLS`] or not positive definite once pinned (a floating island),
//! it is solved by Jacobi-preconditioned CG to 1e-8 relative instead.

#![allow(clippy::needless_range_loop)] // stencil loops index several arrays by cell

use super::coarse_direct::CoarseCholesky;
use crate::{Error, Result};

/// Largest coarsest level (cells) factorised for the direct coarse solve.
pub const DIRECT_COARSE_MAX_CELLS: usize = 32_768;

/// The fine-level definition of a Poisson problem.
#[derive(Debug, Clone)]
pub struct PoissonSystem {
    /// Cells per axis.
    pub n: [usize; 3],
    /// Cell size [m] (cubic cells).
    pub h: f64,
    pub periodic: [bool; 3],
    /// Face coefficients: `beta[0]` on x faces indexed `i + (nx+1)(j + ny k)`, i in 0..=nx
    /// (face i is the left face of cell i; on a periodic axis faces 0 and nx are the same
    /// face and must hold the same value), `beta[1]` on y faces `i + nx(j + (ny+1)k)`,
    /// `beta[2]` on z faces `i + nx(j + ny k)`, k in 0..=nz.
    pub beta: [Vec<f64>; 3],
}

impl PoissonSystem {
    /// Number of faces normal to `axis`.
    pub fn face_count(n: [usize; 3], axis: usize) -> usize {
        let mut m = n;
        m[axis] += 1;
        m[0] * m[1] * m[2]
    }
}

/// Stopping rule of the iterative solve: stop when
/// `max|b - A phi| <= max(relative * max|b|, absolute)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub relative: f64,
    pub absolute: f64,
    pub max_iterations: usize,
}

/// What one solve did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveReport {
    pub iterations: usize,
    /// Final max-norm residual `max|b - A phi|`.
    pub residual: f64,
    /// `max|b|` of the right-hand side (after removing its mean on a singular problem).
    pub rhs_norm: f64,
}

#[derive(Debug, Clone)]
struct Level {
    n: [usize; 3],
    /// Cell size per axis (semi-coarsening makes it anisotropic).
    h: [f64; 3],
    periodic: [bool; 3],
    /// Which axes were coarsened to make the next level.
    coarsen: [bool; 3],
    beta: [Vec<f64>; 3],
    /// beta / h^2 per face.
    w: [Vec<f64>; 3],
    diag: Vec<f64>,
    /// Weights per axis when every face off the non-periodic boundary has the same one
    /// (no mask, constant coefficient): interior cells then skip the weight arrays.
    uniform: Option<[f64; 3]>,
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
}

impl Level {
    fn new(n: [usize; 3], h: [f64; 3], periodic: [bool; 3]) -> Self {
        let cells = n[0] * n[1] * n[2];
        let faces = |a| vec![0.0; PoissonSystem::face_count(n, a)];
        Self {
            n,
            h,
            periodic,
            coarsen: [false; 3],
            beta: [faces(0), faces(1), faces(2)],
            w: [faces(0), faces(1), faces(2)],
            diag: vec![0.0; cells],
            uniform: None,
            x: vec![0.0; cells],
            b: vec![0.0; cells],
            r: vec![0.0; cells],
        }
    }

    fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Weights and diagonal from `beta`.
    fn finish(&mut self) {
        let [nx, ny, nz] = self.n;
        for a in 0..3 {
            let inv_h2 = 1.0 / (self.h[a] * self.h[a]);
            // a periodic axis of one cell couples a cell to itself: no net flux.
            let self_coupled = self.periodic[a] && self.n[a] == 1;
            for (w, b) in self.w[a].iter_mut().zip(&self.beta[a]) {
                *w = if self_coupled { 0.0 } else { b * inv_h2 };
            }
        }
        let (wx, wy, wz) = (&self.w[0], &self.w[1], &self.w[2]);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let c = i + nx * (j + ny * k);
                    let fx = i + (nx + 1) * (j + ny * k);
                    let fy = i + nx * (j + (ny + 1) * k);
                    let mut d = 0.0;
                    // boundary faces of a non-periodic axis act through the ghost -phi: weight 2.
                    let bx = |at_edge: bool, p: bool| if at_edge && !p { 2.0 } else { 1.0 };
                    d += wx[fx] * bx(i == 0, self.periodic[0]);
                    d += wx[fx + 1] * bx(i + 1 == nx, self.periodic[0]);
                    d += wy[fy] * bx(j == 0, self.periodic[1]);
                    d += wy[fy + nx] * bx(j + 1 == ny, self.periodic[1]);
                    d += wz[c] * bx(k == 0, self.periodic[2]);
                    d += wz[c + nx * ny] * bx(k + 1 == nz, self.periodic[2]);
                    self.diag[c] = d;
                }
            }
        }
        self.uniform = self.uniform_weights();
    }

    /// The per-axis weight if all faces off the non-periodic boundary share it.
    fn uniform_weights(&self) -> Option<[f64; 3]> {
        let mut w = [0.0; 3];
        for a in 0..3 {
            let mut m = self.n;
            m[a] += 1;
            let mut value: Option<f64> = None;
            for (f, &v) in self.w[a].iter().enumerate() {
                let along = [f % m[0], (f / m[0]) % m[1], f / (m[0] * m[1])][a];
                if !self.periodic[a] && (along == 0 || along == self.n[a]) {
                    continue;
                }
                match value {
                    None => value = Some(v),
                    Some(u) if u != v => return None,
                    _ => {}
                }
            }
            w[a] = value.unwrap_or(0.0);
        }
        if self.diag.iter().any(|&d| d <= 0.0) {
            return None;
        }
        Some(w)
    }

    /// Sum over real neighbours of w * x_nb for cell (i, j, k).
    #[inline(always)]
    fn offdiag(&self, x: &[f64], i: usize, j: usize, k: usize) -> f64 {
        let [nx, ny, nz] = self.n;
        let c = i + nx * (j + ny * k);
        let fx = i + (nx + 1) * (j + ny * k);
        let fy = i + nx * (j + (ny + 1) * k);
        let nxy = nx * ny;
        let (wx, wy, wz) = (&self.w[0], &self.w[1], &self.w[2]);
        let mut s = 0.0;
        if i > 0 {
            s += wx[fx] * x[c - 1];
        } else if self.periodic[0] {
            s += wx[fx] * x[c + nx - 1];
        }
        if i + 1 < nx {
            s += wx[fx + 1] * x[c + 1];
        } else if self.periodic[0] {
            s += wx[fx + 1] * x[c + 1 - nx];
        }
        if j > 0 {
            s += wy[fy] * x[c - nx];
        } else if self.periodic[1] {
            s += wy[fy] * x[c + nx * (ny - 1)];
        }
        if j + 1 < ny {
            s += wy[fy + nx] * x[c + nx];
        } else if self.periodic[1] {
            s += wy[fy + nx] * x[c - nx * (ny - 1)];
        }
        if k > 0 {
            s += wz[c] * x[c - nxy];
        } else if self.periodic[2] {
            s += wz[c] * x[c + nxy * (nz - 1)];
        }
        if k + 1 < nz {
            s += wz[c + nxy] * x[c + nxy];
        } else if self.periodic[2] {
            s += wz[c + nxy] * x[c - nxy * (nz - 1)];
        }
        s
    }

    /// Sum over real neighbours of w * x_nb, with the uniform fast path for interior cells.
    #[inline(always)]
    fn offdiag_fast(&self, x: &[f64], i: usize, j: usize, k: usize, row: &RowOffsets) -> f64 {
        let nx = self.n[0];
        if let (Some([w0, w1, w2]), true) = (self.uniform, row.interior) {
            if i > 0 && i + 1 < nx {
                let c = (i + nx * (j + self.n[1] * k)) as isize;
                let at = |o: isize| x[(c + o) as usize];
                return w0 * (at(-1) + at(1))
                    + w1 * (at(row.south.unwrap_or(0)) + at(row.north.unwrap_or(0)))
                    + w2 * (at(row.bottom.unwrap_or(0)) + at(row.top.unwrap_or(0)));
            }
        }
        self.offdiag(x, i, j, k)
    }

    /// The entries (row cell, column cell, value) of A on the active cells: the diagonal
    /// and minus the weight of every real neighbour (as [`Self::offdiag`]; a periodic
    /// neighbour met twice appears twice).
    fn matrix_entries(&self) -> Vec<(usize, usize, f64)> {
        let [nx, ny, nz] = self.n;
        let nxy = nx * ny;
        let (wx, wy, wz) = (&self.w[0], &self.w[1], &self.w[2]);
        let mut out = Vec::with_capacity(7 * self.cells());
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let c = i + nx * (j + ny * k);
                    if self.diag[c] <= 0.0 {
                        continue;
                    }
                    let fx = i + (nx + 1) * (j + ny * k);
                    let fy = i + nx * (j + (ny + 1) * k);
                    out.push((c, c, self.diag[c]));
                    let mut nb = |w: f64, other: usize| {
                        if w != 0.0 {
                            out.push((c, other, -w));
                        }
                    };
                    if i > 0 {
                        nb(wx[fx], c - 1);
                    } else if self.periodic[0] {
                        nb(wx[fx], c + nx - 1);
                    }
                    if i + 1 < nx {
                        nb(wx[fx + 1], c + 1);
                    } else if self.periodic[0] {
                        nb(wx[fx + 1], c + 1 - nx);
                    }
                    if j > 0 {
                        nb(wy[fy], c - nx);
                    } else if self.periodic[1] {
                        nb(wy[fy], c + nx * (ny - 1));
                    }
                    if j + 1 < ny {
                        nb(wy[fy + nx], c + nx);
                    } else if self.periodic[1] {
                        nb(wy[fy + nx], c - nx * (ny - 1));
                    }
                    if k > 0 {
                        nb(wz[c], c - nxy);
                    } else if self.periodic[2] {
                        nb(wz[c], c + nxy * (nz - 1));
                    }
                    if k + 1 < nz {
                        nb(wz[c + nxy], c + nxy);
                    } else if self.periodic[2] {
                        nb(wz[c + nxy], c - nxy * (nz - 1));
                    }
                }
            }
        }
        out
    }

    /// out = A x.
    fn apply(&self, x: &[f64], out: &mut [f64]) {
        let [nx, ny, nz] = self.n;
        for k in 0..nz {
            for j in 0..ny {
                let row = self.row_offsets(j, k);
                for i in 0..nx {
                    let c = i + nx * (j + ny * k);
                    out[c] = if self.diag[c] > 0.0 {
                        self.diag[c] * x[c] - self.offdiag_fast(x, i, j, k, &row)
                    } else {
                        0.0
                    };
                }
            }
        }
    }

    /// r = b - A x on this level's own vectors.
    fn residual(&mut self) {
        let [nx, ny, nz] = self.n;
        let mut r = std::mem::take(&mut self.r);
        for k in 0..nz {
            for j in 0..ny {
                let row = self.row_offsets(j, k);
                for i in 0..nx {
                    let c = i + nx * (j + ny * k);
                    r[c] = if self.diag[c] > 0.0 {
                        self.b[c] - self.diag[c] * self.x[c]
                            + self.offdiag_fast(&self.x, i, j, k, &row)
                    } else {
                        0.0
                    };
                }
            }
        }
        self.r = r;
    }

    /// One Gauss-Seidel sweep over the cells of one colour ((i+j+k) % 2 == colour),
    /// in increasing or (reverse) decreasing index order.
    fn relax_colour(&mut self, colour: usize, reverse: bool) {
        let [nx, ny, nz] = self.n;
        let mut x = std::mem::take(&mut self.x);
        let rows: Box<dyn Iterator<Item = (usize, usize)>> = if reverse {
            Box::new(
                (0..nz)
                    .rev()
                    .flat_map(move |k| (0..ny).rev().map(move |j| (j, k))),
            )
        } else {
            Box::new((0..nz).flat_map(move |k| (0..ny).map(move |j| (j, k))))
        };
        for (j, k) in rows {
            let i0 = (j + k + colour) % 2;
            let row = self.row_offsets(j, k);
            if reverse {
                for i in (i0..nx).step_by(2).rev() {
                    self.update_cell(&mut x, i, j, k, &row);
                }
            } else {
                for i in (i0..nx).step_by(2) {
                    self.update_cell(&mut x, i, j, k, &row);
                }
            }
        }
        self.x = x;
    }

    /// Neighbour offsets of row (j, k) across y and z (None at a non-periodic edge or
    /// where the axis carries no coupling).
    #[inline]
    fn row_offsets(&self, j: usize, k: usize) -> RowOffsets {
        let [nx, ny, nz] = self.n;
        let nxy = (nx * ny) as isize;
        let nxi = nx as isize;
        let live = |a: usize| !(self.periodic[a] && self.n[a] == 1);
        let off =
            |idx: usize, n: usize, stride: isize, periodic: bool, up: bool| -> Option<isize> {
                if up {
                    if idx + 1 < n {
                        Some(stride)
                    } else if periodic {
                        Some(-stride * (n as isize - 1))
                    } else {
                        None
                    }
                } else if idx > 0 {
                    Some(-stride)
                } else if periodic {
                    Some(stride * (n as isize - 1))
                } else {
                    None
                }
            };
        let side = |live: bool, o: Option<isize>| if live { o } else { None };
        let south = side(live(1), off(j, ny, nxi, self.periodic[1], false));
        let north = side(live(1), off(j, ny, nxi, self.periodic[1], true));
        let bottom = side(live(2), off(k, nz, nxy, self.periodic[2], false));
        let top = side(live(2), off(k, nz, nxy, self.periodic[2], true));
        let interior = (!live(1) || (south.is_some() && north.is_some()))
            && (!live(2) || (bottom.is_some() && top.is_some()));
        RowOffsets {
            south,
            north,
            bottom,
            top,
            interior,
        }
    }

    /// Gauss-Seidel update of cell (i, j, k) given its row's neighbour offsets.
    #[inline(always)]
    fn update_cell(&self, x: &mut [f64], i: usize, j: usize, k: usize, row: &RowOffsets) {
        let [nx, ny, _] = self.n;
        let c = i + nx * (j + ny * k);
        if let (Some([w0, w1, w2]), true) = (self.uniform, row.interior) {
            if i > 0 && i + 1 < nx {
                let ci = c as isize;
                let at = |x: &[f64], o: isize| x[(ci + o) as usize];
                let s = self.b[c]
                    + w0 * (at(x, -1) + at(x, 1))
                    + w1 * (at(x, row.south.unwrap_or(0)) + at(x, row.north.unwrap_or(0)))
                    + w2 * (at(x, row.bottom.unwrap_or(0)) + at(x, row.top.unwrap_or(0)));
                x[c] = s / (2.0 * (w0 + w1 + w2));
                return;
            }
        }
        let d = self.diag[c];
        if d <= 0.0 {
            return;
        }
        let fx = i + (nx + 1) * (j + ny * k);
        let fy = i + nx * (j + (ny + 1) * k);
        let nxy = nx * ny;
        let (wx, wy, wz) = (&self.w[0], &self.w[1], &self.w[2]);
        let mut s = self.b[c];
        if i > 0 {
            s += wx[fx] * x[c - 1];
        } else if self.periodic[0] {
            s += wx[fx] * x[c + nx - 1];
        }
        if i + 1 < nx {
            s += wx[fx + 1] * x[c + 1];
        } else if self.periodic[0] {
            s += wx[fx + 1] * x[c + 1 - nx];
        }
        if let Some(o) = row.south {
            s += wy[fy] * x[(c as isize + o) as usize];
        }
        if let Some(o) = row.north {
            s += wy[fy + nx] * x[(c as isize + o) as usize];
        }
        if let Some(o) = row.bottom {
            s += wz[c] * x[(c as isize + o) as usize];
        }
        if let Some(o) = row.top {
            s += wz[c + nxy] * x[(c as isize + o) as usize];
        }
        x[c] = s / d;
    }
}

/// Neighbour offsets of one row of cells across y and z.
#[derive(Debug, Clone, Copy)]
struct RowOffsets {
    south: Option<isize>,
    north: Option<isize>,
    bottom: Option<isize>,
    top: Option<isize>,
    /// Every live neighbour across y and z exists (no non-periodic edge).
    interior: bool,
}

/// Multigrid-preconditioned flexible CG for one [`PoissonSystem`].
#[derive(Debug)]
pub struct MultigridSolver {
    levels: Vec<Level>,
    /// No face fixes phi: A is singular (constants), b is made zero-mean.
    singular: bool,
    /// Pre- and post-smoothing sweeps (each a red and a black pass).
    smoothing: usize,
    r: Vec<f64>,
    r_old: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    coarse: [Vec<f64>; 4],
    /// Factorised coarsest level (None: the CG coarse solve).
    coarse_direct: Option<CoarseCholesky>,
}

impl MultigridSolver {
    /// Build the hierarchy for `system`.
    pub fn new(system: &PoissonSystem) -> Result<Self> {
        let n = system.n;
        if n.contains(&0) || system.h.is_nan() || system.h <= 0.0 {
            return Err(Error::invalid(
                "poisson grid",
                format!("{n:?}, h={}", system.h),
                "cells >= 1 per axis, h > 0",
            ));
        }
        for a in 0..3 {
            if system.beta[a].len() != PoissonSystem::face_count(n, a) {
                return Err(Error::invalid(
                    format!("poisson beta[{a}] length"),
                    system.beta[a].len(),
                    format!("{}", PoissonSystem::face_count(n, a)),
                ));
            }
        }
        let mut levels = vec![Level::new(n, [system.h; 3], system.periodic)];
        loop {
            let last = levels.last().expect("one level");
            let coarsen: [bool; 3] = std::array::from_fn(|a| last.n[a] % 2 == 0 && last.n[a] >= 4);
            if !coarsen.iter().any(|&c| c) || last.cells() <= 8 {
                break;
            }
            let cn: [usize; 3] =
                std::array::from_fn(|a| last.n[a] / if coarsen[a] { 2 } else { 1 });
            let ch: [f64; 3] =
                std::array::from_fn(|a| last.h[a] * if coarsen[a] { 2.0 } else { 1.0 });
            let periodic = last.periodic;
            levels.last_mut().expect("one level").coarsen = coarsen;
            levels.push(Level::new(cn, ch, periodic));
        }
        let cells_coarse = levels.last().map(|l| l.cells()).unwrap_or(0);
        let cells = n[0] * n[1] * n[2];
        let mut s = Self {
            levels,
            singular: false,
            smoothing: 2,
            r: vec![0.0; cells],
            r_old: vec![0.0; cells],
            z: vec![0.0; cells],
            p: vec![0.0; cells],
            q: vec![0.0; cells],
            coarse: std::array::from_fn(|_| vec![0.0; cells_coarse]),
            coarse_direct: None,
        };
        s.set_coefficients(&system.beta)?;
        Ok(s)
    }

    /// Number of multigrid levels (for reports).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Replace the face coefficients (same grid) and rebuild the coarse levels in place.
    pub fn set_coefficients(&mut self, beta: &[Vec<f64>; 3]) -> Result<()> {
        for (a, b) in beta.iter().enumerate() {
            if b.len() != self.levels[0].beta[a].len() {
                return Err(Error::invalid(
                    format!("poisson beta[{a}] length"),
                    b.len(),
                    format!("{}", self.levels[0].beta[a].len()),
                ));
            }
            if b.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
                return Err(Error::invalid(
                    format!("poisson beta[{a}]"),
                    "negative or non-finite",
                    "finite values >= 0",
                ));
            }
            self.levels[0].beta[a].copy_from_slice(b);
        }
        // periodic: the wrap face is stored twice, keep both copies equal.
        let l0 = &self.levels[0];
        let mut any_dirichlet = false;
        let [nx, ny, nz] = l0.n;
        for a in 0..3 {
            if l0.periodic[a] {
                continue;
            }
            let stride_face = match a {
                0 => 1,
                1 => nx,
                _ => nx * ny,
            };
            let n_a = l0.n[a];
            for (f, v) in l0.beta[a].iter().enumerate() {
                let along = (f / stride_face) % (n_a + 1);
                if (along == 0 || along == n_a) && *v > 0.0 {
                    any_dirichlet = true;
                }
            }
        }
        let _ = nz;
        self.singular = !any_dirichlet;
        self.levels[0].finish();
        for l in 1..self.levels.len() {
            let (fine, coarse) = self.levels.split_at_mut(l);
            coarsen_coefficients(&fine[l - 1], &mut coarse[0]);
            coarse[0].finish();
        }
        self.coarse_direct = self.factorise_coarsest();
        Ok(())
    }

    /// The direct solver of the coarsest level, if it is small enough and positive
    /// definite on its active cells (one cell pinned on a singular problem).
    fn factorise_coarsest(&self) -> Option<CoarseCholesky> {
        let lvl = self.levels.last().expect("a level");
        let cells = lvl.cells();
        if cells > DIRECT_COARSE_MAX_CELLS {
            return None;
        }
        let mut excluded: Vec<bool> = lvl.diag.iter().map(|&d| d <= 0.0).collect();
        if self.singular {
            let pin = excluded.iter().position(|&e| !e)?;
            excluded[pin] = true;
        }
        CoarseCholesky::new(cells, &lvl.matrix_entries(), &excluded)
    }

    /// `out = A x` on the fine level.
    pub fn apply(&self, x: &[f64], out: &mut [f64]) {
        self.levels[0].apply(x, out);
    }

    /// Solve `A x = b` to `tol`, starting from the given `x`.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64], tol: Tolerance) -> Result<SolveReport> {
        let cells = self.levels[0].cells();
        if b.len() != cells || x.len() != cells {
            return Err(Error::invalid(
                "poisson vector length",
                b.len(),
                format!("{cells}"),
            ));
        }
        let active = |l: &Level, c: usize| l.diag[c] > 0.0;
        // right-hand side, zero-mean over active cells on a singular problem.
        let mut rhs_mean = 0.0;
        if self.singular {
            let (mut s, mut m) = (0.0, 0usize);
            for (c, v) in b.iter().enumerate() {
                if active(&self.levels[0], c) {
                    s += v;
                    m += 1;
                }
            }
            rhs_mean = if m > 0 { s / m as f64 } else { 0.0 };
        }
        let mut rhs_norm: f64 = 0.0;
        for c in 0..cells {
            if active(&self.levels[0], c) {
                rhs_norm = rhs_norm.max((b[c] - rhs_mean).abs());
            } else {
                x[c] = 0.0;
            }
        }
        let target = (tol.relative * rhs_norm).max(tol.absolute);
        // r = b - A x
        self.levels[0].apply(x, &mut self.q);
        let mut res: f64 = 0.0;
        for c in 0..cells {
            self.r[c] = if active(&self.levels[0], c) {
                b[c] - rhs_mean - self.q[c]
            } else {
                0.0
            };
            res = res.max(self.r[c].abs());
        }
        if res <= target {
            return Ok(SolveReport {
                iterations: 0,
                residual: res,
                rhs_norm,
            });
        }
        self.precondition();
        self.p.copy_from_slice(&self.z);
        let mut rz = dot(&self.r, &self.z);
        for it in 1..=tol.max_iterations {
            self.levels[0].apply(&self.p, &mut self.q);
            let pq = dot(&self.p, &self.q);
            if pq.is_nan() || pq <= 0.0 {
                return Err(Error::Numerical {
                    context: "pressure solve (MG-PCG)".into(),
                    detail: format!("p.Ap = {pq} at iteration {it}: operator not positive"),
                });
            }
            let alpha = rz / pq;
            self.r_old.copy_from_slice(&self.r);
            res = 0.0;
            for c in 0..cells {
                x[c] += alpha * self.p[c];
                self.r[c] -= alpha * self.q[c];
                res = res.max(self.r[c].abs());
            }
            if res <= target {
                if self.singular {
                    remove_mean(x, &self.levels[0].diag);
                }
                return Ok(SolveReport {
                    iterations: it,
                    residual: res,
                    rhs_norm,
                });
            }
            self.precondition();
            // flexible (Polak-Ribiere) beta: robust to the inexact coarse solve.
            let mut num = 0.0;
            for c in 0..cells {
                num += self.z[c] * (self.r[c] - self.r_old[c]);
            }
            let rz_new = dot(&self.r, &self.z);
            let beta = (num / rz).max(0.0);
            rz = rz_new;
            for c in 0..cells {
                self.p[c] = self.z[c] + beta * self.p[c];
            }
        }
        Err(Error::Numerical {
            context: "pressure solve (MG-PCG)".into(),
            detail: format!(
                "no convergence in {} iterations: residual {res:e}, target {target:e}",
                tol.max_iterations
            ),
        })
    }

    /// z = V-cycle(r) with zero initial guess.
    fn precondition(&mut self) {
        self.levels[0].b.copy_from_slice(&self.r);
        self.v_cycle(0);
        self.z.copy_from_slice(&self.levels[0].x);
    }

    fn v_cycle(&mut self, l: usize) {
        self.levels[l].x.iter_mut().for_each(|v| *v = 0.0);
        if l + 1 == self.levels.len() {
            self.coarsest_solve();
            return;
        }
        for _ in 0..self.smoothing {
            self.levels[l].relax_colour(0, false);
            self.levels[l].relax_colour(1, false);
        }
        self.levels[l].residual();
        {
            let (fine, coarse) = self.levels.split_at_mut(l + 1);
            restrict(&fine[l], &mut coarse[0]);
        }
        self.v_cycle(l + 1);
        {
            let (fine, coarse) = self.levels.split_at_mut(l + 1);
            prolong_add(&coarse[0], &mut fine[l]);
        }
        for _ in 0..self.smoothing {
            self.levels[l].relax_colour(1, true);
            self.levels[l].relax_colour(0, true);
        }
    }

    /// The coarsest level: direct solve if factorised, else [`Self::coarsest_cg`].
    fn coarsest_solve(&mut self) {
        let singular = self.singular;
        let Some(direct) = self.coarse_direct.as_mut() else {
            self.coarsest_cg();
            return;
        };
        let lvl = self.levels.last_mut().expect("a level");
        if singular {
            remove_mean(&mut lvl.b, &lvl.diag);
        }
        direct.solve(&lvl.b, &mut lvl.x);
        if singular {
            remove_mean(&mut lvl.x, &lvl.diag);
        }
    }

    /// Jacobi-PCG on the coarsest level to 1e-8 relative (or 500 iterations).
    fn coarsest_cg(&mut self) {
        let singular = self.singular;
        let lvl = self.levels.last_mut().expect("a level");
        let cells = lvl.cells();
        let [r, z, p, q] = &mut self.coarse;
        if singular {
            let b = std::mem::take(&mut lvl.b);
            let mut bb = b;
            remove_mean(&mut bb, &lvl.diag);
            lvl.b = bb;
        }
        for c in 0..cells {
            r[c] = lvl.b[c];
            z[c] = if lvl.diag[c] > 0.0 {
                r[c] / lvl.diag[c]
            } else {
                0.0
            };
            p[c] = z[c];
        }
        let b_norm = r[..cells].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if b_norm == 0.0 {
            return;
        }
        let mut rz = dot(&r[..cells], &z[..cells]);
        if rz <= 0.0 {
            return;
        }
        for _ in 0..500 {
            lvl.apply(&p[..cells], &mut q[..cells]);
            let pq = dot(&p[..cells], &q[..cells]);
            if pq.is_nan() || pq <= 0.0 {
                break;
            }
            let alpha = rz / pq;
            let mut res: f64 = 0.0;
            for c in 0..cells {
                lvl.x[c] += alpha * p[c];
                r[c] -= alpha * q[c];
                res = res.max(r[c].abs());
            }
            if res <= 1e-8 * b_norm {
                break;
            }
            for c in 0..cells {
                z[c] = if lvl.diag[c] > 0.0 {
                    r[c] / lvl.diag[c]
                } else {
                    0.0
                };
            }
            let rz_new = dot(&r[..cells], &z[..cells]);
            if rz <= 0.0 || rz_new <= 0.0 {
                break;
            }
            let beta = rz_new / rz;
            rz = rz_new;
            for c in 0..cells {
                p[c] = z[c] + beta * p[c];
            }
        }
        if singular {
            let mut x = std::mem::take(&mut lvl.x);
            remove_mean(&mut x, &lvl.diag);
            lvl.x = x;
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Subtract the mean over active cells (diag > 0).
fn remove_mean(x: &mut [f64], diag: &[f64]) {
    let (mut s, mut m) = (0.0, 0usize);
    for (v, d) in x.iter().zip(diag) {
        if *d > 0.0 {
            s += v;
            m += 1;
        }
    }
    if m == 0 {
        return;
    }
    let mean = s / m as f64;
    for (v, d) in x.iter_mut().zip(diag) {
        if *d > 0.0 {
            *v -= mean;
        }
    }
}

/// Index of the face normal to `axis` at logical (i, j, k) of a grid of `n` cells.
#[inline]
fn face_index(n: [usize; 3], axis: usize, i: usize, j: usize, k: usize) -> usize {
    let mut m = n;
    m[axis] += 1;
    i + m[0] * (j + m[1] * k)
}

/// Coarse face coefficients from the fine ones (see the module doc).
fn coarsen_coefficients(fine: &Level, coarse: &mut Level) {
    let f: [usize; 3] = std::array::from_fn(|a| if fine.coarsen[a] { 2 } else { 1 });
    let nf = fine.n;
    let nc = coarse.n;
    for a in 0..3 {
        let mut mc = nc;
        mc[a] += 1;
        let (t1, t2) = crate::fluid::boundary::tangential_axes(a);
        for kk in 0..mc[2] {
            for jj in 0..mc[1] {
                for ii in 0..mc[0] {
                    let cidx = [ii, jj, kk];
                    let along = cidx[a];
                    let mut sum = 0.0;
                    let mut lines = 0.0;
                    for c1 in 0..f[t1] {
                        for c2 in 0..f[t2] {
                            let mut fi = [0usize; 3];
                            fi[t1] = cidx[t1] * f[t1] + c1;
                            fi[t2] = cidx[t2] * f[t2] + c2;
                            let b_at = |pos: isize| -> f64 {
                                let mut g = fi;
                                let m = nf[a] as isize;
                                // faces 0..=nf; on a periodic axis wrap into 0..nf
                                let p = if fine.periodic[a] {
                                    pos.rem_euclid(m)
                                } else {
                                    pos
                                };
                                g[a] = p as usize;
                                fine.beta[a][face_index(nf, a, g[0], g[1], g[2])]
                            };
                            // the fine face lying on the coarse face plane
                            let line = b_at((along * f[a]) as isize);
                            sum += line;
                            lines += 1.0;
                        }
                    }
                    coarse.beta[a][face_index(nc, a, ii, jj, kk)] = sum / lines;
                }
            }
        }
    }
}

/// Coarse right-hand side = mean of the children's residuals.
fn restrict(fine: &Level, coarse: &mut Level) {
    let f: [usize; 3] = std::array::from_fn(|a| if fine.coarsen[a] { 2 } else { 1 });
    let nf = fine.n;
    let nc = coarse.n;
    let inv = 1.0 / (f[0] * f[1] * f[2]) as f64;
    for k in 0..nc[2] {
        for j in 0..nc[1] {
            for i in 0..nc[0] {
                let mut s = 0.0;
                for dk in 0..f[2] {
                    for dj in 0..f[1] {
                        let base = nf[0] * ((j * f[1] + dj) + nf[1] * (k * f[2] + dk));
                        for di in 0..f[0] {
                            s += fine.r[base + i * f[0] + di];
                        }
                    }
                }
                let c = i + nc[0] * (j + nc[1] * k);
                // a coarse cell cut off by blocked lines carries no equation
                coarse.b[c] = if coarse.diag[c] > 0.0 { s * inv } else { 0.0 };
            }
        }
    }
}

/// Fine x += coarse x of the parent cell (piecewise constant), on active fine cells.
fn prolong_add(coarse: &Level, fine: &mut Level) {
    let f: [usize; 3] = std::array::from_fn(|a| if fine.coarsen[a] { 2 } else { 1 });
    let nf = fine.n;
    let nc = coarse.n;
    for k in 0..nf[2] {
        for j in 0..nf[1] {
            let cbase = nc[0] * (j / f[1] + nc[1] * (k / f[2]));
            let fbase = nf[0] * (j + nf[1] * k);
            for i in 0..nf[0] {
                if fine.diag[fbase + i] > 0.0 {
                    fine.x[fbase + i] += coarse.x[cbase + i / f[0]];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(n: [usize; 3], periodic: [bool; 3], dirichlet: bool) -> PoissonSystem {
        let beta = std::array::from_fn(|a| {
            let mut m = n;
            m[a] += 1;
            let mut v = vec![1.0; m[0] * m[1] * m[2]];
            if !periodic[a] && !dirichlet {
                for k in 0..m[2] {
                    for j in 0..m[1] {
                        for i in 0..m[0] {
                            let along = [i, j, k][a];
                            if along == 0 || along == n[a] {
                                v[i + m[0] * (j + m[1] * k)] = 0.0;
                            }
                        }
                    }
                }
            }
            v
        });
        PoissonSystem {
            n,
            h: 1.0 / n[0] as f64,
            periodic,
            beta,
        }
    }

    fn check(sys: PoissonSystem, max_its: usize) {
        let mut mg = MultigridSolver::new(&sys).unwrap();
        let cells = sys.n.iter().product::<usize>();
        // a smooth-plus-rough right-hand side
        let b: Vec<f64> = (0..cells)
            .map(|c| ((c * 7919) % 113) as f64 / 113.0 - 0.5 + (c as f64 * 0.01).sin())
            .collect();
        let mut x = vec![0.0; cells];
        let tol = Tolerance {
            relative: 1e-10,
            absolute: 0.0,
            max_iterations: max_its,
        };
        let rep = mg.solve(&b, &mut x, tol).unwrap();
        // verify independently: residual of the returned x
        let mut ax = vec![0.0; cells];
        mg.apply(&x, &mut ax);
        let mean = if mg.singular {
            b.iter().sum::<f64>() / cells as f64
        } else {
            0.0
        };
        let res = b
            .iter()
            .zip(&ax)
            .map(|(b, a)| (b - mean - a).abs())
            .fold(0.0, f64::max);
        assert!(
            res <= 1e-10 * rep.rhs_norm * 1.0001,
            "{res} vs {}",
            rep.rhs_norm
        );
        assert!(rep.iterations <= max_its);
    }

    /// The direct coarse solve leaves the multigrid result as the CG coarse solve had it:
    /// the same iterations (residual reduction) and the same solution within the
    /// solver tolerance, on a Dirichlet, a singular Neumann and an all-periodic problem.
    #[test]
    fn direct_coarse_solve_matches_the_iterative_one() {
        for sys in [
            system([32, 32, 32], [false; 3], true),
            system([16, 32, 8], [false; 3], false),
            system([16, 16, 16], [true; 3], false),
            system([24, 20, 1], [true, false, true], false),
        ] {
            let cells = sys.n.iter().product::<usize>();
            let b: Vec<f64> = (0..cells)
                .map(|c| ((c * 7919) % 113) as f64 / 113.0 - 0.5 + (c as f64 * 0.01).sin())
                .collect();
            let tol = Tolerance {
                relative: 1e-10,
                absolute: 0.0,
                max_iterations: 100,
            };
            let mut direct = MultigridSolver::new(&sys).unwrap();
            assert!(direct.coarse_direct.is_some(), "{:?}", sys.n);
            let mut iterative = MultigridSolver::new(&sys).unwrap();
            iterative.coarse_direct = None;
            let mut x_direct = vec![0.0; cells];
            let mut x_iterative = vec![0.0; cells];
            let rd = direct.solve(&b, &mut x_direct, tol).unwrap();
            let ri = iterative.solve(&b, &mut x_iterative, tol).unwrap();
            assert!(
                rd.iterations <= ri.iterations,
                "{:?}: {rd:?} vs {ri:?}",
                sys.n
            );
            assert!(rd.residual <= 1e-10 * rd.rhs_norm);
            // both solve A x = b to 1e-10 relative residual: their difference is
            // bounded by that residual over the smallest eigenvalue of A
            let scale = x_iterative.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let diff = x_direct
                .iter()
                .zip(&x_iterative)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(diff <= 1e-8 * scale, "{:?}: {diff} vs {scale}", sys.n);
        }
    }

    #[test]
    fn dirichlet_box_converges_fast() {
        check(system([32, 32, 32], [false; 3], true), 20);
    }

    #[test]
    fn neumann_box_singular_converges() {
        check(system([16, 32, 8], [false; 3], false), 25);
    }

    #[test]
    fn periodic_slab_and_odd_sizes() {
        check(system([24, 20, 1], [true, false, true], false), 30);
        check(system([15, 12, 6], [true, true, false], true), 40);
    }
}
