//! Random dense packing (`placement = "random-dense"`): every centre is drawn uniformly
//! at random in the box, then the overlaps are relaxed away by sweeps of pairwise
//! overlap-removal moves over a cell grid until no pair and no wall overlaps.
//!
//! Each sweep visits the particles in their (random) order and moves every overlapping
//! pair apart along its line of centres, half each (a moving sphere and a sphere of an
//! earlier group: the moving one the whole way), to a contact distance inflated by
//! [`INFLATION`]; a centre that would leave the box is put back one radius inside a wall
//! face, and wraps on a periodic axis (pairs see the nearest image). The run ends with a
//! sweep that moves nothing and finds every pair gap `|x_i - x_j| - r_i - r_j >= 0` (exact
//! in floating point) and every wall gap `>= 0` to round-off (centres are clamped to
//! `[lo + r, hi - r]`, so a wall gap is at worst a few ulp of the coordinate below zero).
//! The grid is rebuilt every sweep by a counting sort into buffers allocated once, so a
//! sweep is O(N) and allocates nothing.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The largest solid fraction of the region that `random-dense` accepts. The relaxation
/// of harmonic soft spheres reaches zero overlap below their jamming fraction (0.64 for
/// frictionless monodisperse spheres, O'Hern et al. 2003, Phys. Rev. E 68, 011306); walls
/// lower the reachable fraction of a finite region (5 000 grains of 0.4-0.6 mm in a walled
/// cube: 0.58 in 529 sweeps, 0.60 in 5 548), so the limit keeps a margin below it.
pub const MAX_VOLUME_FRACTION: f64 = 0.58;

/// Pairs are pushed apart to (1 + INFLATION) times their contact distance, so that the
/// true gaps become non-negative after finitely many sweeps.
pub const INFLATION: f64 = 1e-3;

/// Sweeps before the packing is given up (and the request refused).
pub const MAX_SWEEPS: usize = 20_000;

/// The box the centres are packed in: plane walls at `lo` and `hi` on every axis that is
/// not `periodic`.
#[derive(Debug, Clone, Copy)]
pub struct PackBox {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub periodic: [bool; 3],
}

/// Why a packing was not reached: overlaps left after [`MAX_SWEEPS`] sweeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unreached {
    pub sweeps: usize,
    /// Overlapping pairs left.
    pub overlapping_pairs: usize,
    /// Largest overlap left, as a fraction of the pair's contact distance.
    pub worst_overlap: f64,
}

/// Shortest periodic axis for spheres of largest diameter `d_max` (pairs then see at most
/// one image of each other).
pub fn min_periodic_length(d_max: f64) -> f64 {
    2.0 * d_max * (1.0 + INFLATION)
}

/// Centres for spheres of `radii` in `bx`, none overlapping another or `obstacles`
/// (spheres of earlier groups, `(centre, radius)`, which do not move). Every extent of
/// the box must be at least the largest diameter, and every periodic one at least
/// [`min_periodic_length`]; the caller checks both. Also returns the sweeps it took.
pub fn pack(
    radii: &[f64],
    bx: &PackBox,
    obstacles: &[([f64; 3], f64)],
    rng: &mut ChaCha8Rng,
) -> Result<(Vec<[f64; 3]>, usize), Unreached> {
    let n = radii.len();
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    // earlier spheres that can touch a new one: within reach of the box on wall axes
    let r_obs_max = obstacles.iter().map(|o| o.1).fold(0.0, f64::max);
    let reach = (2.0 * r_max).max(r_max + r_obs_max) * (1.0 + INFLATION);
    let near = |c: &[f64; 3]| {
        (0..3).all(|a| bx.periodic[a] || (c[a] > bx.lo[a] - reach && c[a] < bx.hi[a] + reach))
    };
    let mut x: Vec<[f64; 3]> = Vec::with_capacity(n + obstacles.len());
    let mut r: Vec<f64> = Vec::with_capacity(n + obstacles.len());
    for &ri in radii {
        x.push([0.0; 3]);
        r.push(ri);
    }
    for o in obstacles.iter().filter(|o| near(&o.0)) {
        x.push(o.0);
        r.push(o.1);
    }
    let with_obstacles = x.len() > n;
    let mut p = Packer::new(x, r, n, *bx, reach);
    // centres uniform in the box; clear of the earlier groups' spheres where possible (a
    // new sphere drawn inside a cage of fixed spheres could not be relaxed out of it)
    if with_obstacles {
        p.sort_into_cells(n);
    }
    for i in 0..n {
        let ri = p.r[i];
        for _ in 0..if with_obstacles { OBSTACLE_ATTEMPTS } else { 1 } {
            p.x[i] = [0, 1, 2].map(|a| {
                if bx.periodic[a] {
                    rng.gen_range(bx.lo[a]..bx.hi[a])
                } else {
                    let (a0, a1) = (bx.lo[a] + ri, bx.hi[a] - ri);
                    rng.gen_range(a0.min(a1)..=a1.max(a0))
                }
            });
            if !with_obstacles || p.clear_of_binned(i) {
                break;
            }
        }
    }
    p.build_list();
    for sweep in 1..=MAX_SWEEPS {
        if !p.list_valid() {
            p.build_list();
        }
        if p.sweep(true).overlapping_pairs == 0 {
            if !p.list_valid() {
                p.build_list();
            }
            if p.sweep(false).overlapping_pairs == 0 {
                p.wrap();
                p.x.truncate(n);
                return Ok((p.x, sweep));
            }
        }
    }
    if !p.list_valid() {
        p.build_list();
    }
    let left = p.sweep(false);
    Err(Unreached {
        sweeps: MAX_SWEEPS,
        ..left
    })
}

/// Draws of a new centre clear of earlier groups' spheres before the last one is kept.
const OBSTACLE_ATTEMPTS: usize = 100;

/// Neighbour-list skin as a fraction of the largest contact distance.
const SKIN: f64 = 0.1;

/// Each pair is moved OVER_RELAXATION times its overlap apart (successive over-relaxation
/// of the Gauss-Seidel sweep, Young 1954, Trans. AMS 76, 92). Measured on 5 000 grains of
/// 0.4-0.6 mm at 0.55 in a walled cube: 522 sweeps at 1.0, 161 at 1.5, 92 at 1.7; 1.9
/// diverges, so 1.5 keeps a margin.
const OVER_RELAXATION: f64 = 1.5;

struct Packer {
    /// Centres: the `moving` new spheres first, then the earlier groups' spheres.
    x: Vec<[f64; 3]>,
    r: Vec<f64>,
    moving: usize,
    bx: PackBox,
    length: [f64; 3],
    /// Cells per axis and their edges (>= the largest contact distance + skin).
    cells: [usize; 3],
    edge: [f64; 3],
    /// Counting-sort grid: the spheres of cell c are items[start[c]..start[c + 1]].
    start: Vec<usize>,
    items: Vec<usize>,
    cell_of: Vec<usize>,
    /// Verlet list: the pairs closer than their inflated contact distance + `skin` when
    /// built, from the centres `x_ref`; valid while no sphere has moved more than skin / 2.
    pairs: Vec<[usize; 2]>,
    x_ref: Vec<[f64; 3]>,
    skin: f64,
}

impl Packer {
    fn new(x: Vec<[f64; 3]>, r: Vec<f64>, moving: usize, bx: PackBox, reach: f64) -> Self {
        let length = [0, 1, 2].map(|a| bx.hi[a] - bx.lo[a]);
        let total = x.len();
        let skin = SKIN * reach;
        // cells of edge >= reach + skin, coarsened until there are at most 4 per sphere (+ 64)
        let mut h = (reach + skin).max(f64::MIN_POSITIVE);
        let mut cells;
        loop {
            cells = length.map(|l| (l / h).floor().clamp(1.0, 1e6) as usize);
            if (cells[0] * cells[1] * cells[2]) as f64 <= 4.0 * total as f64 + 64.0 {
                break;
            }
            h *= 1.26;
        }
        let edge = [0, 1, 2].map(|a| length[a] / cells[a] as f64);
        let ncell = cells[0] * cells[1] * cells[2];
        Self {
            x,
            r,
            moving,
            bx,
            length,
            cells,
            edge,
            start: vec![0; ncell + 1],
            items: vec![0; total],
            cell_of: vec![0; total],
            pairs: Vec::with_capacity(8 * total),
            x_ref: vec![[0.0; 3]; moving],
            skin,
        }
    }

    fn cell_coord(&self, c: &[f64; 3], a: usize) -> usize {
        let k = ((c[a] - self.bx.lo[a]) / self.edge[a]).floor();
        (k.max(0.0) as usize).min(self.cells[a] - 1)
    }

    /// Periodic coordinates back into [lo, hi).
    fn wrap(&mut self) {
        for i in 0..self.moving {
            for a in 0..3 {
                if self.bx.periodic[a] {
                    let mut v =
                        self.bx.lo[a] + (self.x[i][a] - self.bx.lo[a]).rem_euclid(self.length[a]);
                    if v >= self.bx.hi[a] {
                        v = self.bx.lo[a];
                    }
                    self.x[i][a] = v;
                }
            }
        }
    }

    /// Pair separation `x_i - x_j`, the nearest image on periodic axes.
    fn separation(&self, i: usize, j: usize) -> [f64; 3] {
        let (xi, xj) = (self.x[i], self.x[j]);
        [0, 1, 2].map(|a| {
            let d = xi[a] - xj[a];
            if self.bx.periodic[a] {
                d - self.length[a] * (d / self.length[a]).round()
            } else {
                d
            }
        })
    }

    /// Sort the spheres into cells (counting sort) and list the pairs in reach + skin.
    fn build_list(&mut self) {
        self.wrap();
        self.sort_into_cells(0);
        self.pairs.clear();
        let cells = self.cells;
        let (mut nx, mut ny, mut nz) = ([0; 3], [0; 3], [0; 3]);
        for i in 0..self.moving {
            self.x_ref[i] = self.x[i];
            let k = self.cell_of[i];
            let (cx, cy, cz) = (
                k % cells[0],
                (k / cells[0]) % cells[1],
                k / (cells[0] * cells[1]),
            );
            let mx = self.neighbours(0, cx, &mut nx);
            let my = self.neighbours(1, cy, &mut ny);
            let mz = self.neighbours(2, cz, &mut nz);
            for &kz in &nz[..mz] {
                for &ky in &ny[..my] {
                    for &kx in &nx[..mx] {
                        let cell = (kz * cells[1] + ky) * cells[0] + kx;
                        for s in self.start[cell]..self.start[cell + 1] {
                            let j = self.items[s];
                            if j < self.moving && j <= i {
                                continue;
                            }
                            let d = self.separation(i, j);
                            let cut = (self.r[i] + self.r[j]) * (1.0 + INFLATION) + self.skin;
                            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cut * cut {
                                self.pairs.push([i, j]);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Counting sort of the spheres `from..` into cells: cell c holds
    /// items[start[c]..start[c + 1]].
    fn sort_into_cells(&mut self, from: usize) {
        let total = self.x.len();
        self.start.iter_mut().for_each(|s| *s = 0);
        for i in from..total {
            let c = self.x[i];
            let k = (self.cell_coord(&c, 2) * self.cells[1] + self.cell_coord(&c, 1))
                * self.cells[0]
                + self.cell_coord(&c, 0);
            self.cell_of[i] = k;
            self.start[k + 1] += 1;
        }
        for k in 0..self.start.len() - 1 {
            self.start[k + 1] += self.start[k];
        }
        // start[k + 1] is now the end of cell k; filling back to front moves it to the start
        for i in (from..total).rev() {
            let k = self.cell_of[i];
            self.start[k + 1] -= 1;
            self.items[self.start[k + 1]] = i;
        }
        // shift back by one cell, so that cell k is items[start[k]..start[k + 1]]
        for k in 0..self.start.len() - 1 {
            self.start[k] = self.start[k + 1];
        }
        let last = self.start.len() - 1;
        self.start[last] = total - from;
    }

    /// Sphere `i` overlaps none of the spheres in the cells (at its current centre).
    fn clear_of_binned(&self, i: usize) -> bool {
        let c = self.x[i];
        let (cx, cy, cz) = (
            self.cell_coord(&c, 0),
            self.cell_coord(&c, 1),
            self.cell_coord(&c, 2),
        );
        let (mut nx, mut ny, mut nz) = ([0; 3], [0; 3], [0; 3]);
        let mx = self.neighbours(0, cx, &mut nx);
        let my = self.neighbours(1, cy, &mut ny);
        let mz = self.neighbours(2, cz, &mut nz);
        for &kz in &nz[..mz] {
            for &ky in &ny[..my] {
                for &kx in &nx[..mx] {
                    let cell = (kz * self.cells[1] + ky) * self.cells[0] + kx;
                    for s in self.start[cell]..self.start[cell + 1] {
                        let j = self.items[s];
                        let d = self.separation(i, j);
                        let contact = self.r[i] + self.r[j];
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < contact * contact {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    /// The list still holds every pair that can be in reach: no sphere moved > skin / 2.
    fn list_valid(&self) -> bool {
        let limit = 0.25 * self.skin * self.skin;
        self.x[..self.moving]
            .iter()
            .zip(&self.x_ref)
            .all(|(x, x0)| (0..3).map(|a| (x[a] - x0[a]).powi(2)).sum::<f64>() <= limit)
    }

    /// Cells next to cell coordinate `c` along axis `a` (each once), into `out`.
    fn neighbours(&self, a: usize, c: usize, out: &mut [usize; 3]) -> usize {
        let n = self.cells[a];
        if self.bx.periodic[a] {
            match n {
                1 => {
                    out[0] = 0;
                    1
                }
                2 => {
                    *out = [c, 1 - c, 0];
                    2
                }
                _ => {
                    *out = [(c + n - 1) % n, c, (c + 1) % n];
                    3
                }
            }
        } else {
            let mut m = 0;
            for k in [c.wrapping_sub(1), c, c + 1] {
                if k < n {
                    out[m] = k;
                    m += 1;
                }
            }
            m
        }
    }

    /// Centre `c` of radius `r` put back inside the box on the wall axes.
    fn clamp(&self, c: &mut [f64; 3], r: f64) {
        for (a, v) in c.iter_mut().enumerate() {
            if !self.bx.periodic[a] {
                *v = v.max(self.bx.lo[a] + r).min(self.bx.hi[a] - r);
            }
        }
    }

    /// One pass over the listed pairs. With `relax`, every pair closer than its inflated
    /// contact distance is moved apart; the counts are of true overlaps met (before a move).
    fn sweep(&mut self, relax: bool) -> Unreached {
        let mut overlapping_pairs = 0;
        let mut worst_overlap: f64 = 0.0;
        for p in 0..self.pairs.len() {
            let [i, j] = self.pairs[p];
            let d = self.separation(i, j);
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let contact = self.r[i] + self.r[j];
            let target = contact * (1.0 + INFLATION);
            if d2 >= target * target {
                continue;
            }
            let dist = d2.sqrt();
            if dist < contact {
                overlapping_pairs += 1;
                worst_overlap = worst_overlap.max((contact - dist) / contact);
            }
            if !relax {
                continue;
            }
            // pairwise overlap removal along the line of centres, the repulsion step of the
            // force-biased algorithm (Moscinski, Bargiel, Rycerz & Jacobs 1989, Mol. Simul.
            // 3, 201) at fixed diameters, done Gauss-Seidel
            let unit = if dist > 0.0 {
                [d[0] / dist, d[1] / dist, d[2] / dist]
            } else {
                [1.0, 0.0, 0.0]
            };
            let push = OVER_RELAXATION * (target - dist);
            let moving_j = j < self.moving;
            let share = if moving_j { 0.5 } else { 1.0 };
            let mut xi = self.x[i];
            for a in 0..3 {
                xi[a] += share * push * unit[a];
            }
            self.clamp(&mut xi, self.r[i]);
            self.x[i] = xi;
            if moving_j {
                let mut xj = self.x[j];
                for a in 0..3 {
                    xj[a] -= share * push * unit[a];
                }
                self.clamp(&mut xj, self.r[j]);
                self.x[j] = xj;
            }
        }
        Unreached {
            sweeps: 0,
            overlapping_pairs,
            worst_overlap,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use std::f64::consts::PI;

    /// `n` radii (diameters uniform in 0.4-0.6 mm, or 0.5 mm) in a cube that they fill
    /// to `phi`, packed.
    fn packed(
        n: usize,
        poly: bool,
        phi: f64,
        periodic: bool,
    ) -> (Vec<[f64; 3]>, Vec<f64>, PackBox) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let radii: Vec<f64> = (0..n)
            .map(|_| {
                if poly {
                    0.5 * rng.gen_range(4e-4..=6e-4)
                } else {
                    2.5e-4
                }
            })
            .collect();
        let solid: f64 = radii.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).sum();
        let side = (solid / phi).cbrt();
        let bx = PackBox {
            lo: [1e-3, -2e-3, 0.0],
            hi: [1e-3 + side, -2e-3 + side, side],
            periodic: [periodic; 3],
        };
        let (x, _) = pack(&radii, &bx, &[], &mut rng).unwrap();
        (x, radii, bx)
    }

    fn separation(x: &[[f64; 3]], i: usize, j: usize, bx: &PackBox) -> [f64; 3] {
        [0, 1, 2].map(|a| {
            let d = x[i][a] - x[j][a];
            let l = bx.hi[a] - bx.lo[a];
            if bx.periodic[a] {
                d - l * (d / l).round()
            } else {
                d
            }
        })
    }

    /// Smallest pair gap |x_i - x_j| - r_i - r_j over all pairs (brute force).
    fn min_pair_gap(x: &[[f64; 3]], r: &[f64], bx: &PackBox) -> f64 {
        let mut gap = f64::INFINITY;
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let d = separation(x, i, j, bx);
                let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                gap = gap.min(dist - r[i] - r[j]);
            }
        }
        gap
    }

    /// Smallest wall gap over the wall axes; every periodic coordinate is in [lo, hi).
    fn min_wall_gap(x: &[[f64; 3]], r: &[f64], bx: &PackBox) -> f64 {
        let mut gap = f64::INFINITY;
        for (c, ri) in x.iter().zip(r) {
            for a in 0..3 {
                if bx.periodic[a] {
                    assert!(c[a] >= bx.lo[a] && c[a] < bx.hi[a], "{c:?}");
                } else {
                    gap = gap.min(c[a] - ri - bx.lo[a]).min(bx.hi[a] - c[a] - ri);
                }
            }
        }
        gap
    }

    /// Fabric tensor <n n^T> of the pairs closer than 1.1 contact distances whose
    /// midpoint is at least `margin` from every wall, and their number.
    fn fabric(x: &[[f64; 3]], r: &[f64], bx: &PackBox, margin: f64) -> ([[f64; 3]; 3], usize) {
        let mut f = [[0.0; 3]; 3];
        let mut m = 0;
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let d = separation(x, i, j, bx);
                let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let mid = [0, 1, 2].map(|a| x[j][a] + 0.5 * d[a]);
                let inside = (0..3).all(|a| {
                    bx.periodic[a] || (mid[a] - bx.lo[a] >= margin && bx.hi[a] - mid[a] >= margin)
                });
                if dist < 1.1 * (r[i] + r[j]) && inside {
                    m += 1;
                    for a in 0..3 {
                        for b in 0..3 {
                            f[a][b] += d[a] * d[b] / (dist * dist);
                        }
                    }
                }
            }
        }
        (f.map(|row| row.map(|v| v / m as f64)), m)
    }

    /// Solid fraction of slabs of thickness `dz` along axis `a` (exact sphere-slab volumes,
    /// pi * int (r^2 - (t - c)^2) dt over the slab).
    fn profile(x: &[[f64; 3]], r: &[f64], bx: &PackBox, a: usize, dz: f64) -> Vec<f64> {
        let l = bx.hi[a] - bx.lo[a];
        let n = (l / dz).floor() as usize;
        let area: f64 = (0..3)
            .filter(|&b| b != a)
            .map(|b| bx.hi[b] - bx.lo[b])
            .product();
        let prim = |t: f64, c: f64, r: f64| PI * (r * r * t - (t - c).powi(3) / 3.0);
        (0..n)
            .map(|k| {
                let (s0, s1) = (bx.lo[a] + k as f64 * dz, bx.lo[a] + (k + 1) as f64 * dz);
                let v: f64 = x
                    .iter()
                    .zip(r)
                    .map(|(p, &ri)| {
                        let (t0, t1) = (s0.max(p[a] - ri), s1.min(p[a] + ri));
                        if t1 > t0 {
                            prim(t1, p[a], ri) - prim(t0, p[a], ri)
                        } else {
                            0.0
                        }
                    })
                    .sum();
                v / (area * dz)
            })
            .collect()
    }

    fn assert_isotropic(f: [[f64; 3]; 3], m: usize, what: &str) {
        // 3 % of 1/3; the sampling error of a diagonal entry is sqrt(Var(n_x^2) / m) =
        // sqrt((1/5 - 1/9) / m), 0.0027 at m = 12 000 (n uniform on the sphere)
        for a in 0..3 {
            for b in 0..3 {
                let want = if a == b { 1.0 / 3.0 } else { 0.0 };
                assert!(
                    (f[a][b] - want).abs() <= 0.01,
                    "{what}: fabric {f:?} of {m} pairs"
                );
            }
        }
    }

    #[test]
    fn no_overlap_at_030_and_055_with_walls_and_periodic() {
        for &(n, poly, phi, periodic) in &[
            (3000, true, 0.30, false),
            (3000, true, 0.55, false),
            (3000, false, 0.55, false),
            (3000, true, 0.55, true),
            (3000, false, 0.30, true),
        ] {
            let (x, r, bx) = packed(n, poly, phi, periodic);
            assert_eq!(x.len(), n);
            let pair = min_pair_gap(&x, &r, &bx);
            assert!(
                pair >= 0.0,
                "phi {phi} poly {poly} periodic {periodic}: pair gap {pair}"
            );
            // wall gap >= 0 to round-off: 1e-12 of a diameter
            let wall = min_wall_gap(&x, &r, &bx);
            assert!(wall >= -5e-16, "phi {phi}: wall gap {wall}");
            // the relaxation leaves the pairs it separated touching: the packing is dense,
            // not a dilute random set (at most 1.001 contact distances apart)
            let touching = (0..n)
                .filter(|&i| {
                    (0..n).any(|j| {
                        let d = separation(&x, i, j, &bx);
                        j != i
                            && (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
                                < (1.0 + 1.5 * INFLATION) * (r[i] + r[j])
                    })
                })
                .count();
            println!("phi {phi} poly {poly} periodic {periodic}: pair gap {pair:e}, wall gap {wall:e}, {touching} of {n} touch");
        }
    }

    #[test]
    fn isotropic_at_030_and_055() {
        for &(phi, poly) in &[(0.30, true), (0.55, true), (0.55, false)] {
            let (x, r, bx) = packed(8000, poly, phi, true);
            let (f, m) = fabric(&x, &r, &bx, 0.0);
            println!("periodic phi {phi} poly {poly}: {m} pairs, fabric {f:?}");
            assert_isotropic(f, m, &format!("periodic, phi {phi}"));
            // with walls: the pairs at least 3 diameters from every wall
            let (x, r, bx) = packed(8000, poly, phi, false);
            let (f, m) = fabric(&x, &r, &bx, 1.8e-3);
            println!("walled phi {phi} poly {poly}: {m} interior pairs, fabric {f:?}");
            assert_isotropic(f, m, &format!("walled, phi {phi}"));
        }
    }

    #[test]
    fn density_is_flat_away_from_walls() {
        for &phi in &[0.30, 0.55] {
            let (x, r, bx) = packed(8000, true, phi, false);
            // sampling error of a slab's fraction for independent centres (an upper bound for
            // a packing, whose structure factor S(0) < 1): sqrt(E[v^2] / (E[v]^2 N_slab))
            let v: Vec<f64> = r.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).collect();
            let ev = v.iter().sum::<f64>() / v.len() as f64;
            let ev2 = v.iter().map(|v| v * v).sum::<f64>() / v.len() as f64;
            for a in 0..3 {
                let dz = 1e-3;
                let slabs = profile(&x, &r, &bx, a, dz);
                // slabs at least 2 mm (4 mean diameters) from both walls
                let inner = &slabs[2..slabs.len() - 2];
                let mean = inner.iter().sum::<f64>() / inner.len() as f64;
                let area: f64 = (0..3)
                    .filter(|&b| b != a)
                    .map(|b| bx.hi[b] - bx.lo[b])
                    .product();
                let n_slab = mean * area * dz / ev;
                let sigma = (ev2 / (ev * ev * n_slab)).sqrt();
                let worst = inner
                    .iter()
                    .map(|v| (v / mean - 1.0).abs())
                    .fold(0.0, f64::max);
                println!("phi {phi} axis {a}: slabs {slabs:.3?}, interior mean {mean:.4}, worst {worst:.4} = {:.2} sigma", worst / sigma);
                assert!(
                    worst <= 3.0 * sigma,
                    "phi {phi} axis {a}: worst {worst} > 3 x {sigma}: {slabs:?}"
                );
                // the wall layers are no denser than the interior: nothing is squeezed out to the walls
                assert!(
                    slabs[0] < mean && slabs[slabs.len() - 1] < mean,
                    "phi {phi} axis {a}: {slabs:?}"
                );
            }
        }
    }
}
