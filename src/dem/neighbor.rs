//! Cell-list + Verlet-skin neighbour search, O(N).
//!
//! A half list (partner j > i) in compressed rows: the entries of particle i are
//! `start[i]..start[i+1]`, sorted by partner index. Each entry carries the periodic
//! image shift and the tangential history of the contact, which survives rebuilds
//! (merged by partner index) and is reset on separation.
//!
//! A second, near list (a subsequence of the Verlet entries) holds only the pairs whose
//! surfaces were closer than a small gap delta at its build; it stays valid while twice
//! the distance any particle can have moved since (bounded by the sum of dt max|v| over
//! the steps) stays below delta, and is rebuilt from the Verlet entries otherwise. Only
//! near pairs can touch, so the force pass visits them alone: same pairs, same order,
//! same result as visiting every Verlet entry, at a fraction of the cost. Its transpose
//! (`near_incoming`) lets each particle gather the reactions of its pairs in a fixed
//! order, so results are bit-identical for any number of threads.

use super::domain::Domain;
use crate::{Error, Result};
use rayon::prelude::*;

/// One neighbour pair (i, partner).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairEntry {
    pub partner: u32,
    /// Index into [`NeighborList::shifts`] (0 = no shift).
    pub shift: u8,
    /// The pair exchanged a force at the last force evaluation.
    pub touching: bool,
}

/// One near pair: its Verlet entry and a copy of what the force pass reads every step, so
/// the pass streams this compact array instead of the (2-3x longer) Verlet entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NearEntry {
    /// Index into [`NeighborList::entries`] and [`NeighborList::history`].
    pub entry: u32,
    pub partner: u32,
    pub shift: u8,
    /// Equal to `entries[entry].touching` (the force pass writes both).
    pub touching: bool,
}

/// Cell-list-built Verlet list.
#[derive(Debug, Clone, Default)]
pub struct NeighborList {
    /// Verlet skin [m]: pairs closer than r_i + r_j + skin are listed.
    pub skin: f64,
    pub start: Vec<u32>,
    pub entries: Vec<PairEntry>,
    /// Accumulated tangential displacement (shear history) of each entry [m]; zero unless
    /// the pair is in contact.
    pub history: Vec<[f64; 3]>,
    /// Periodic image shifts: the pair vector is x_i - x_j - shifts[entry.shift].
    pub shifts: Vec<[f64; 3]>,
    /// Positions at the last build (for the half-skin rebuild criterion).
    pub reference_position: Vec<[f64; 3]>,
    /// Number of builds so far.
    pub builds: u64,
    /// Near list: `near[near_start[i]..near_start[i+1]]` are particle i's pairs (in
    /// increasing entry order) closer than `near_gap` at the near build.
    pub near_start: Vec<u32>,
    pub near: Vec<NearEntry>,
    /// Transpose of the near list: indices into `near` of the pairs whose partner is j,
    /// in increasing order of i.
    pub near_incoming_start: Vec<u32>,
    pub near_incoming: Vec<u32>,
    /// Surface gap below which a pair enters the near list [m].
    pub near_gap: f64,
    /// Upper bound on the distance any particle moved since the near build [m].
    near_travel: f64,
    /// Upper bound on the largest distance of a particle from its reference position [m]
    /// (the sum of the per-step travel bounds since the build or the last exact test).
    pub(crate) verlet_travel: f64,
    near_valid: bool,
    /// Number of near-list builds so far.
    pub near_builds: u64,
    // scratch, reused between builds
    cell_start: Vec<u32>,
    cell_particles: Vec<u32>,
    particle_cell: Vec<u32>,
    old_start: Vec<u32>,
    old_entries: Vec<PairEntry>,
    old_history: Vec<[f64; 3]>,
    near_fill: Vec<u32>,
}

/// Cell grid geometry for one build.
#[derive(Debug, Clone, Copy)]
struct CellGrid {
    lo: [f64; 3],
    cell_size: [f64; 3],
    n: [usize; 3],
    periodic: [bool; 3],
}

impl CellGrid {
    #[inline]
    fn coord(&self, x: [f64; 3]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for d in 0..3 {
            let f = ((x[d] - self.lo[d]) / self.cell_size[d]).floor();
            c[d] = if f < 0.0 {
                0
            } else {
                (f as usize).min(self.n[d] - 1)
            };
        }
        c
    }
    #[inline]
    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.n[0] * (c[1] + self.n[1] * c[2])
    }
}

impl NeighborList {
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            ..Default::default()
        }
    }

    /// Number of pair entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Entries of particle i.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.start[i] as usize..self.start[i + 1] as usize
    }

    /// Largest squared displacement since the last build exceeds (skin/2)^2?
    pub fn needs_rebuild(&self, position: &[[f64; 3]]) -> bool {
        if self.reference_position.len() != position.len() {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        position
            .par_iter()
            .zip(self.reference_position.par_iter())
            .any(|(x, r)| {
                let d = [x[0] - r[0], x[1] - r[1], x[2] - r[2]];
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > limit
            })
    }

    /// Rebuild from current positions. `index_map` maps previous particle indices to
    /// current ones (`u32::MAX` = removed) when particles were removed since the last
    /// build; histories of surviving pairs are carried over.
    pub fn build(
        &mut self,
        position: &[[f64; 3]],
        radius: &[f64],
        domain: &Domain,
        index_map: Option<&[u32]>,
    ) -> Result<()> {
        let n = position.len();
        // keep the old list for history carry-over
        std::mem::swap(&mut self.old_start, &mut self.start);
        std::mem::swap(&mut self.old_entries, &mut self.entries);
        std::mem::swap(&mut self.old_history, &mut self.history);
        if let Some(map) = index_map {
            self.remap_old(map, n);
        }
        if self.old_start.len() < n + 1 && !self.old_start.is_empty() && index_map.is_none() {
            // particles appended since the last build: they have no old pairs
            let last = *self.old_start.last().expect("non-empty");
            self.old_start.resize(n + 1, last);
        }
        if self.old_start.len() != n + 1 {
            self.old_start.clear();
            self.old_start.resize(n + 1, 0);
            self.old_entries.clear();
            self.old_history.clear();
        }

        let r_max = radius.iter().cloned().fold(0.0, f64::max);
        let cutoff = 2.0 * r_max + self.skin;
        let grid = self.cell_grid(position, domain, cutoff)?;
        self.shifts = shift_table(domain);
        self.bin(position, &grid);

        // parallel search over fixed-size chunks of particles, concatenated in order
        const CHUNK: usize = 1024;
        let skin = self.skin;
        let cell_start = &self.cell_start;
        let cell_particles = &self.cell_particles;
        let particle_cell = &self.particle_cell;
        let extent = domain.extent();
        let chunks: Vec<(Vec<u32>, Vec<PairEntry>)> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut counts = Vec::with_capacity(CHUNK);
                let mut found: Vec<PairEntry> = Vec::with_capacity(CHUNK * 8);
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let before = found.len();
                    let ci = particle_cell[i] as usize;
                    let cc = [
                        ci % grid.n[0],
                        (ci / grid.n[0]) % grid.n[1],
                        ci / (grid.n[0] * grid.n[1]),
                    ];
                    for dz in -1i64..=1 {
                        for dy in -1i64..=1 {
                            for dx in -1i64..=1 {
                                let Some((cell, shift_code, shift)) =
                                    neighbour_cell(&grid, cc, [dx, dy, dz], extent)
                                else {
                                    continue;
                                };
                                let (a, b) =
                                    (cell_start[cell] as usize, cell_start[cell + 1] as usize);
                                for &j in &cell_particles[a..b] {
                                    let j = j as usize;
                                    if j <= i {
                                        continue;
                                    }
                                    let d = [
                                        position[i][0] - position[j][0] - shift[0],
                                        position[i][1] - position[j][1] - shift[1],
                                        position[i][2] - position[j][2] - shift[2],
                                    ];
                                    let reach = radius[i] + radius[j] + skin;
                                    if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach {
                                        found.push(PairEntry {
                                            partner: j as u32,
                                            shift: shift_code,
                                            touching: false,
                                        });
                                    }
                                }
                            }
                        }
                    }
                    found[before..].sort_unstable_by_key(|e| e.partner);
                    counts.push((found.len() - before) as u32);
                }
                (counts, found)
            })
            .collect();

        self.start.clear();
        self.start.reserve(n + 1);
        self.start.push(0);
        self.entries.clear();
        let mut total = 0u32;
        for (counts, found) in &chunks {
            for &k in counts {
                total += k;
                self.start.push(total);
            }
            self.entries.extend_from_slice(found);
        }
        self.history.clear();
        self.history.resize(self.entries.len(), [0.0; 3]);
        self.carry_history(n);
        self.reference_position.clear();
        self.reference_position.extend_from_slice(position);
        self.verlet_travel = 0.0;
        self.builds += 1;
        self.near_valid = false;
        Ok(())
    }

    /// Forget the near list (it is rebuilt before the next force pass).
    pub fn invalidate_near(&mut self) {
        self.near_valid = false;
    }

    /// Every particle moved by at most `distance` [m] since the last call.
    pub fn add_travel(&mut self, distance: f64) {
        self.near_travel += distance;
        self.verlet_travel += distance;
    }

    /// The half-skin criterion (every particle within skin/2 of its position at the build,
    /// so no pair outside the list can touch), tested without reading the positions while
    /// the travel bound stays below skin/2; past it, the exact displacements are measured
    /// once and become the new bound.
    pub fn verlet_is_valid(&mut self, position: &[[f64; 3]]) -> bool {
        let half_skin = 0.5 * self.skin;
        if self.reference_position.len() != position.len() {
            return false;
        }
        if self.verlet_travel < half_skin {
            return true;
        }
        // exact largest displacement (max is order-independent: same for any thread count)
        let largest_sq = position
            .par_iter()
            .zip(self.reference_position.par_iter())
            .map(|(x, r)| {
                let d = [x[0] - r[0], x[1] - r[1], x[2] - r[2]];
                let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                // a non-finite position fails the test (then the rebuild reports it)
                if d2.is_nan() {
                    f64::INFINITY
                } else {
                    d2
                }
            })
            .reduce(|| 0.0, f64::max);
        self.verlet_travel = largest_sq.sqrt();
        self.verlet_travel <= half_skin
    }

    /// Is the near list still complete for contacts reaching `margin` [m] beyond touching?
    /// A pair outside it had a gap >= near_gap at the near build, and each partner has
    /// moved by at most `near_travel` since, so its gap is >= near_gap - 2 near_travel.
    pub fn near_is_valid(&self, margin: f64) -> bool {
        // NaN travel (a non-finite velocity) also forces a rebuild
        self.near_valid && 2.0 * self.near_travel + margin < self.near_gap
    }

    /// Build the near list from the Verlet entries with gap `near_gap` [m].
    pub fn build_near(&mut self, position: &[[f64; 3]], radius: &[f64], near_gap: f64) {
        let n = self.start.len().saturating_sub(1);
        self.near_gap = near_gap;
        self.near_start.clear();
        self.near_start.reserve(n + 1);
        self.near_start.push(0);
        self.near.clear();
        for i in 0..n {
            let (xi, ri) = (position[i], radius[i]);
            for e in self.start[i] as usize..self.start[i + 1] as usize {
                let entry = self.entries[e];
                let j = entry.partner as usize;
                let s = self.shifts[entry.shift as usize];
                let d = [
                    xi[0] - position[j][0] - s[0],
                    xi[1] - position[j][1] - s[1],
                    xi[2] - position[j][2] - s[2],
                ];
                let reach = ri + radius[j] + near_gap;
                // a touching pair always stays (its reset on separation happens in the pass)
                if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach || entry.touching {
                    self.near.push(NearEntry {
                        entry: e as u32,
                        partner: entry.partner,
                        shift: entry.shift,
                        touching: entry.touching,
                    });
                }
            }
            self.near_start.push(self.near.len() as u32);
        }
        // transpose, in increasing order of i (the near entries are in increasing e)
        self.near_incoming_start.clear();
        self.near_incoming_start.resize(n + 1, 0);
        for near in &self.near {
            self.near_incoming_start[near.partner as usize + 1] += 1;
        }
        for j in 0..n {
            self.near_incoming_start[j + 1] += self.near_incoming_start[j];
        }
        self.near_incoming.clear();
        self.near_incoming.resize(self.near.len(), 0);
        let fill = &mut self.near_fill;
        fill.clear();
        fill.extend_from_slice(&self.near_incoming_start);
        for (k, near) in self.near.iter().enumerate() {
            let j = near.partner as usize;
            self.near_incoming[fill[j] as usize] = k as u32;
            fill[j] += 1;
        }
        self.near_travel = 0.0;
        self.near_valid = true;
        self.near_builds += 1;
    }

    fn cell_grid(&self, position: &[[f64; 3]], domain: &Domain, cutoff: f64) -> Result<CellGrid> {
        let mut lo = domain.lo;
        let mut hi = domain.hi;
        let mut periodic = [false; 3];
        for d in 0..3 {
            periodic[d] = domain.is_periodic(d);
            if !periodic[d] {
                // non-periodic axes: cover the particles too (they may be outside an open box)
                for x in position {
                    lo[d] = lo[d].min(x[d]);
                    hi[d] = hi[d].max(x[d]);
                }
            }
        }
        let mut n = [1usize; 3];
        let mut cell_size = [0.0; 3];
        for d in 0..3 {
            let len = hi[d] - lo[d];
            let cells = ((len / cutoff).floor() as usize).clamp(1, 1 << 20);
            if periodic[d] && cells < 3 {
                return Err(Error::invalid(
                    format!("domain length along periodic axis {d}"),
                    len,
                    format!(">= 3 x (largest diameter + skin) = {} m", 3.0 * cutoff),
                ));
            }
            n[d] = cells;
            cell_size[d] = len.max(f64::MIN_POSITIVE) / cells as f64;
        }
        // cap the total number of cells to a multiple of the particle count
        let total = n[0] * n[1] * n[2];
        let limit = (8 * position.len()).max(64);
        if total > limit {
            let factor = (total as f64 / limit as f64).cbrt();
            for d in 0..3 {
                if !periodic[d] {
                    n[d] = ((n[d] as f64 / factor).floor() as usize).max(1);
                    cell_size[d] = (hi[d] - lo[d]).max(f64::MIN_POSITIVE) / n[d] as f64;
                }
            }
        }
        Ok(CellGrid {
            lo,
            cell_size,
            n,
            periodic,
        })
    }

    /// Counting sort of particles into cells (particles in each cell in index order).
    fn bin(&mut self, position: &[[f64; 3]], grid: &CellGrid) {
        let n_cells = grid.n[0] * grid.n[1] * grid.n[2];
        self.particle_cell.clear();
        self.particle_cell
            .extend(position.iter().map(|&x| grid.index(grid.coord(x)) as u32));
        self.cell_start.clear();
        self.cell_start.resize(n_cells + 1, 0);
        for &c in &self.particle_cell {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_particles.clear();
        self.cell_particles.resize(position.len(), 0);
        let mut fill = self.cell_start.clone();
        for (i, &c) in self.particle_cell.iter().enumerate() {
            self.cell_particles[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
    }

    /// Copy histories of pairs present before and after the rebuild (merge by partner).
    fn carry_history(&mut self, n: usize) {
        if self.old_entries.is_empty() {
            return;
        }
        let old_start = &self.old_start;
        let old_entries = &self.old_entries;
        let old_history = &self.old_history;
        let start = &self.start;
        const CHUNK: usize = 2048;
        type Task<'a> = (usize, &'a mut [PairEntry], &'a mut [[f64; 3]]);
        let mut slices: Vec<Task> = Vec::new();
        let mut rest: &mut [PairEntry] = &mut self.entries;
        let mut rest_h: &mut [[f64; 3]] = &mut self.history;
        let mut i0 = 0;
        while i0 < n {
            let i1 = (i0 + CHUNK).min(n);
            let len = (start[i1] - start[i0]) as usize;
            let (head, tail) = rest.split_at_mut(len);
            let (head_h, tail_h) = rest_h.split_at_mut(len);
            slices.push((i0, head, head_h));
            rest = tail;
            rest_h = tail_h;
            i0 = i1;
        }
        slices.into_par_iter().for_each(|(i0, chunk, chunk_h)| {
            let base = start[i0] as usize;
            let i1 = (i0 + CHUNK).min(n);
            for i in i0..i1 {
                let (a, b) = (start[i] as usize - base, start[i + 1] as usize - base);
                let o0 = old_start[i] as usize;
                let old = &old_entries[o0..old_start[i + 1] as usize];
                let mut k = 0;
                for e in a..b {
                    let partner = chunk[e].partner;
                    while k < old.len() && old[k].partner < partner {
                        k += 1;
                    }
                    if k < old.len() && old[k].partner == partner && old[k].shift == chunk[e].shift
                    {
                        chunk_h[e] = old_history[o0 + k];
                        chunk[e].touching = old[k].touching;
                    }
                }
            }
        });
    }

    /// Apply an old -> new index map (after removals) to the previous list.
    /// Renumber the old list by `map` (old index -> new, `u32::MAX` = removed): removals
    /// keep the order, a spatial sort permutes it. A pair whose two particles the map puts
    /// in the other order is stored from the other side (i < j): its tangential history,
    /// the displacement of i relative to j, changes sign and its image shift is mirrored.
    fn remap_old(&mut self, map: &[u32], n_new: usize) {
        let n_old = self.old_start.len().saturating_sub(1);
        // (a map also covering particles appended since the last build, e.g. a sort right
        // after an insertion: they have no old pairs)
        if n_old > map.len() {
            self.old_start.clear();
            self.old_entries.clear();
            self.old_history.clear();
            return;
        }
        let mut pairs: Vec<(u32, PairEntry, [f64; 3])> = Vec::with_capacity(self.old_entries.len());
        for (i_old, &i_new) in map[..n_old].iter().enumerate() {
            if i_new == u32::MAX {
                continue;
            }
            for k in self.old_start[i_old] as usize..self.old_start[i_old + 1] as usize {
                let e = self.old_entries[k];
                let j_new = map[e.partner as usize];
                if j_new == u32::MAX {
                    continue;
                }
                let h = self.old_history[k];
                if i_new < j_new {
                    pairs.push((
                        i_new,
                        PairEntry {
                            partner: j_new,
                            ..e
                        },
                        h,
                    ));
                } else {
                    let entry = PairEntry {
                        partner: i_new,
                        shift: mirrored_shift(e.shift),
                        touching: e.touching,
                    };
                    pairs.push((j_new, entry, [-h[0], -h[1], -h[2]]));
                }
            }
        }
        // (already in order for an order-preserving map; a stable sort keeps it)
        pairs.sort_by_key(|(i, e, _)| (*i, e.partner));
        let mut start = vec![0u32; n_new + 1];
        for (i, _, _) in &pairs {
            start[*i as usize + 1] += 1;
        }
        for i in 0..n_new {
            start[i + 1] += start[i];
        }
        self.old_start = start;
        self.old_entries = pairs.iter().map(|(_, e, _)| *e).collect();
        self.old_history = pairs.iter().map(|(_, _, h)| *h).collect();
    }
}

/// The code of the opposite image shift in [`shift_table`]'s numbering (0 = none, then
/// the 26 shifts in z-, y-, x-major order without the centre): shifts[mirrored(c)] =
/// -shifts[c].
fn mirrored_shift(code: u8) -> u8 {
    if code == 0 {
        return 0;
    }
    // position in the full 27-entry (sz, sy, sx) cube, centre = 13
    let full = if code <= 13 { code - 1 } else { code };
    let opposite = 26 - full;
    if opposite < 13 {
        opposite + 1
    } else {
        opposite
    }
}

/// The 27 periodic image shifts of a domain (index 0 = no shift).
fn shift_table(domain: &Domain) -> Vec<[f64; 3]> {
    let ext = domain.extent();
    let mut t = Vec::with_capacity(27);
    t.push([0.0; 3]);
    for sz in -1i64..=1 {
        for sy in -1i64..=1 {
            for sx in -1i64..=1 {
                if sx == 0 && sy == 0 && sz == 0 {
                    continue;
                }
                t.push([sx as f64 * ext[0], sy as f64 * ext[1], sz as f64 * ext[2]]);
            }
        }
    }
    t
}

/// Index in [`shift_table`] of an image (sx, sy, sz) in {-1, 0, 1}^3.
fn shift_code(s: [i64; 3]) -> u8 {
    if s == [0, 0, 0] {
        return 0;
    }
    let k = ((s[2] + 1) * 9 + (s[1] + 1) * 3 + (s[0] + 1)) as u8; // 0..27, 13 is zero
    if k < 13 {
        k + 1
    } else {
        k
    }
}

/// The neighbouring cell at offset `o` from `c`, with the image shift that must be
/// subtracted from x_i - x_j, or None outside a non-periodic grid.
#[inline]
fn neighbour_cell(
    grid: &CellGrid,
    c: [usize; 3],
    o: [i64; 3],
    extent: [f64; 3],
) -> Option<(usize, u8, [f64; 3])> {
    let mut cc = [0usize; 3];
    let mut image = [0i64; 3];
    for d in 0..3 {
        let v = c[d] as i64 + o[d];
        let n = grid.n[d] as i64;
        if v < 0 || v >= n {
            if !grid.periodic[d] {
                return None;
            }
            // j lives in the cell on the other side: its image is shifted by -/+ L
            image[d] = if v < 0 { 1 } else { -1 };
            cc[d] = v.rem_euclid(n) as usize;
        } else {
            cc[d] = v as usize;
        }
    }
    // x_j image = x_j - image * L  =>  x_i - x_j_image = x_i - x_j + image*L; store -image
    let s = [-image[0], -image[1], -image[2]];
    let shift = [
        s[0] as f64 * extent[0],
        s[1] as f64 * extent[1],
        s[2] as f64 * extent[2],
    ];
    Some((grid.index(cc), shift_code(s), shift))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::domain::Boundary;
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_mirrored_shift_code_names_the_opposite_image() {
        let domain = Domain::new([0.0; 3], [1.0, 2.0, 3.0], [Boundary::Periodic; 3]).unwrap();
        let table = shift_table(&domain);
        assert_eq!(table.len(), 27);
        for (code, s) in table.iter().enumerate() {
            let m = mirrored_shift(code as u8) as usize;
            assert_eq!(table[m], [-s[0], -s[1], -s[2]], "code {code}");
            assert_eq!(mirrored_shift(m as u8) as usize, code);
        }
    }

    fn brute_force(x: &[[f64; 3]], r: &[f64], skin: f64, domain: &Domain) -> Vec<(usize, usize)> {
        let ext = domain.extent();
        let mut pairs = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let mut d2 = 0.0;
                for a in 0..3 {
                    let mut d = x[i][a] - x[j][a];
                    if domain.is_periodic(a) {
                        d -= ext[a] * (d / ext[a]).round();
                    }
                    d2 += d * d;
                }
                let reach = r[i] + r[j] + skin;
                if d2 < reach * reach {
                    pairs.push((i, j));
                }
            }
        }
        pairs
    }

    #[test]
    fn cell_list_finds_exactly_the_brute_force_pairs() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for periodic in [false, true] {
            let b = if periodic {
                Boundary::Periodic
            } else {
                Boundary::Open
            };
            let domain = Domain::new([0.0; 3], [1.0, 0.8, 0.6], [b; 3]).unwrap();
            let n = 600;
            let x: Vec<[f64; 3]> = (0..n)
                .map(|_| {
                    [
                        rng.gen::<f64>(),
                        0.8 * rng.gen::<f64>(),
                        0.6 * rng.gen::<f64>(),
                    ]
                })
                .collect();
            let r: Vec<f64> = (0..n).map(|_| 0.02 + 0.03 * rng.gen::<f64>()).collect();
            let mut list = NeighborList::new(0.01);
            list.build(&x, &r, &domain, None).unwrap();
            let mut got: Vec<(usize, usize)> = (0..n)
                .flat_map(|i| {
                    let l = &list;
                    l.range(i).map(move |k| (i, l.entries[k].partner as usize))
                })
                .collect();
            got.sort();
            assert_eq!(
                got,
                brute_force(&x, &r, 0.01, &domain),
                "periodic={periodic}"
            );
            // the near list with the whole skin as its gap holds every entry, and its
            // transpose lists, for each j, the entries whose partner is j in increasing i
            list.build_near(&x, &r, 0.01);
            assert_eq!(list.near.len(), list.len());
            let mut transposed = 0;
            for j in 0..n {
                let incoming = &list.near_incoming[list.near_incoming_start[j] as usize
                    ..list.near_incoming_start[j + 1] as usize];
                for &k in incoming {
                    let near = list.near[k as usize];
                    assert_eq!(near.partner as usize, j);
                    assert_eq!(list.entries[near.entry as usize].partner as usize, j);
                    assert_eq!(list.entries[near.entry as usize].shift, near.shift);
                }
                assert!(incoming.windows(2).all(|w| w[0] < w[1]));
                transposed += incoming.len();
            }
            assert_eq!(transposed, list.len());
        }
    }

    #[test]
    fn half_skin_test_uses_the_travel_bound_then_the_exact_displacement() {
        let domain = Domain::open([0.0; 3], [1.0; 3]).unwrap();
        let r = vec![0.01; 2];
        let mut x = vec![[0.2, 0.5, 0.5], [0.6, 0.5, 0.5]];
        let mut list = NeighborList::new(0.02);
        assert!(!list.verlet_is_valid(&x), "no build yet");
        list.build(&x, &r, &domain, None).unwrap();
        // a particle moved by more than skin/2, but the bound says nothing moved: the
        // bound is trusted (the step guarantees it bounds every move)
        x[0][0] += 0.011;
        assert!(list.verlet_is_valid(&x));
        // the bound reaches skin/2: exact test; the real move is beyond skin/2
        list.add_travel(0.011);
        assert!(!list.verlet_is_valid(&x));
        // back within skin/2: the exact displacement (0.004) replaces the larger bound
        x[0][0] -= 0.007;
        assert!(list.verlet_is_valid(&x));
        assert!((list.verlet_travel - 0.004).abs() < 1e-12);
        list.add_travel(0.005);
        assert!(list.verlet_is_valid(&x), "0.004 + 0.005 < skin/2 = 0.01");
        list.add_travel(0.002);
        assert!(list.verlet_is_valid(&x), "the exact move is still 0.004");
        x[1][1] = f64::NAN;
        list.add_travel(0.01);
        assert!(!list.verlet_is_valid(&x), "a non-finite position fails");
        // a build starts a new bound
        x[1][1] = 0.5;
        list.build(&x, &r, &domain, None).unwrap();
        assert_eq!(list.verlet_travel, 0.0);
        assert!(list.verlet_is_valid(&x));
    }
}
