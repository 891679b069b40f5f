//! Direct solve of the coarsest multigrid level: a sparse Cholesky factorisation
//! (faer, approximate-minimum-degree ordering) of the level's symmetric positive
//! definite operator, computed once when the hierarchy's coefficients are set and
//! reused by every V-cycle.
//!
//! Use: [`CoarseCholesky::new`] with the level's cell count, its matrix entries and the
//! cells that carry no unknown (inactive cells; on a singular Neumann / all-periodic
//! problem also one pinned cell, whose value is 0); then [`CoarseCholesky::solve`]
//! writes `x = A^-1 b` on the unknowns and 0 on the excluded cells. Pinning one cell of
//! a singular problem whose right-hand side sums to zero satisfies the pinned cell's
//! equation too (the rows of A sum to zero), so the solution is exact up to the
//! constant that the caller removes.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

/// No unknown for this cell.
const EXCLUDED: usize = usize::MAX;

/// The cached factorisation of one coarsest level.
pub struct CoarseCholesky {
    /// Unknown index of each cell ([`EXCLUDED`] for a cell without one).
    unknown: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    /// Numerical values of the factor L.
    values: Vec<f64>,
    /// Right-hand side / solution on the unknowns.
    work: Vec<f64>,
    /// Scratch of the triangular solves.
    stack: MemBuffer,
}

impl std::fmt::Debug for CoarseCholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CoarseCholesky")
            .field("unknowns", &self.work.len())
            .field("factor_values", &self.values.len())
            .finish()
    }
}

impl CoarseCholesky {
    /// Factorise the operator given by `entries` (cell row, cell column, value; repeated
    /// positions are summed) on the cells not `excluded`. `None` if the operator is not
    /// positive definite there (e.g. a floating island of cells), so the caller keeps
    /// its iterative coarse solve.
    pub fn new(cells: usize, entries: &[(usize, usize, f64)], excluded: &[bool]) -> Option<Self> {
        let mut unknown = vec![EXCLUDED; cells];
        let mut n = 0;
        for (c, u) in unknown.iter_mut().enumerate() {
            if !excluded[c] {
                *u = n;
                n += 1;
            }
        }
        if n == 0 {
            return None;
        }
        let mut triplets: Vec<Triplet<usize, usize, f64>> = entries
            .iter()
            .filter(|&&(r, c, _)| unknown[r] != EXCLUDED && unknown[c] != EXCLUDED)
            .map(|&(r, c, v)| Triplet::new(unknown[r], unknown[c], v))
            .collect();
        triplets.sort_by_key(|t| (t.col, t.row));
        triplets.dedup_by(|later, kept| {
            let same = later.row == kept.row && later.col == kept.col;
            if same {
                kept.val += later.val;
            }
            same
        });
        if has_floating_component(n, &triplets) {
            return None;
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).ok()?;
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .ok()?;
        let mut values = vec![0.0; symbolic.len_val()];
        let mut scratch = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .ok()?;
        let stack = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        Some(Self {
            unknown,
            symbolic,
            values,
            work: vec![0.0; n],
            stack,
        })
    }

    /// `x = A^-1 b` on the unknowns, 0 on the excluded cells.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) {
        for (c, &u) in self.unknown.iter().enumerate() {
            if u != EXCLUDED {
                self.work[u] = b[c];
            }
        }
        let n = self.work.len();
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.work, n, 1),
            Par::Seq,
            MemStack::new(&mut self.stack),
        );
        for (c, &u) in self.unknown.iter().enumerate() {
            x[c] = if u == EXCLUDED { 0.0 } else { self.work[u] };
        }
    }
}

/// Whether some connected set of unknowns has every row summing to zero (to round-off):
/// no Dirichlet face and no pinned or excluded neighbour holds its level, so the
/// operator is singular there.
fn has_floating_component(n: usize, triplets: &[Triplet<usize, usize, f64>]) -> bool {
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut row_sum = vec![0.0; n];
    let mut diagonal = vec![0.0f64; n];
    for t in triplets {
        row_sum[t.row] += t.val;
        if t.row == t.col {
            diagonal[t.row] += t.val;
        } else if t.val != 0.0 {
            let (a, b) = (root(&mut parent, t.row), root(&mut parent, t.col));
            parent[a] = b;
        }
    }
    // a component is held if any of its rows has a clearly positive row sum
    let mut held = vec![false; n];
    for u in 0..n {
        if row_sum[u].abs() > 1e-10 * diagonal[u].abs() {
            let r = root(&mut parent, u);
            held[r] = true;
        }
    }
    (0..n).any(|u| {
        let r = root(&mut parent, u);
        !held[r]
    })
}
