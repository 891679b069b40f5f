//! Storage of one staggered (MAC) velocity component with one ghost layer on
//! every side.
//!
//! Component `d` (0 = u, 1 = v, 2 = w) lives on the faces normal to axis `d`:
//! face (i, j, k) of `u` sits at x = origin_x + i h, y = origin_y + (j + 1/2) h,
//! z = origin_z + (k + 1/2) h with i in 0..=nx, j in 0..ny, k in 0..nz (and
//! likewise for `v`, `w` with the roles of the axes exchanged). Face i of `u` is
//! the left face of cell i. Logical indices run from -1 to n (ghosts) in every
//! direction; the ghosts carry the boundary conditions.

/// One velocity component on its faces, with a ghost layer.
#[derive(Debug, Clone, PartialEq)]
pub struct StaggeredField {
    /// The normal axis of the faces (0, 1, 2).
    pub(in crate::fluid) axis: usize,
    /// Logical (non-ghost) counts per direction: the cell counts with `+1` along `axis`.
    pub(in crate::fluid) n: [usize; 3],
    /// Padded counts (`n + 2`).
    pub(in crate::fluid) padded: [usize; 3],
    /// Index strides of the padded array.
    pub(in crate::fluid) stride: [usize; 3],
    pub(in crate::fluid) data: Vec<f64>,
}

impl StaggeredField {
    /// A zero field of component `axis` on a grid of `cells` cells per direction.
    pub fn zeros(cells: [usize; 3], axis: usize) -> Self {
        let mut n = cells;
        n[axis] += 1;
        let padded = [n[0] + 2, n[1] + 2, n[2] + 2];
        let stride = [1, padded[0], padded[0] * padded[1]];
        Self {
            axis,
            n,
            padded,
            stride,
            data: vec![0.0; padded[0] * padded[1] * padded[2]],
        }
    }

    /// The normal axis of the faces (0 = u, 1 = v, 2 = w).
    pub fn axis(&self) -> usize {
        self.axis
    }

    /// Logical (non-ghost) face counts per direction (cell counts, +1 along `axis`).
    pub fn n(&self) -> [usize; 3] {
        self.n
    }

    /// Padded counts per direction (`n + 2`).
    pub fn padded(&self) -> [usize; 3] {
        self.padded
    }

    /// Index strides of the padded array.
    pub fn stride(&self) -> [usize; 3] {
        self.stride
    }

    /// The padded values [m/s], ghosts included, indexed by [`StaggeredField::at`].
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    /// The padded values to be written in place (the length stays fixed).
    pub fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// Index of logical face (i, j, k); each may be -1 ..= n (ghosts).
    #[inline]
    pub fn at(&self, i: isize, j: isize, k: isize) -> usize {
        (i + 1) as usize + self.stride[1] * (j + 1) as usize + self.stride[2] * (k + 1) as usize
    }

    /// Value of logical face (i, j, k) (non-negative, non-ghost indices).
    #[inline]
    pub fn get(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[self.at(i as isize, j as isize, k as isize)]
    }

    /// Write logical face (i, j, k) (non-negative, non-ghost indices).
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, k: usize, value: f64) {
        let idx = self.at(i as isize, j as isize, k as isize);
        self.data[idx] = value;
    }

    /// Logical indices of a padded index (may be -1 or n for ghosts).
    #[inline]
    pub fn logical(&self, idx: usize) -> [isize; 3] {
        let i = idx % self.padded[0];
        let j = (idx / self.padded[0]) % self.padded[1];
        let k = idx / self.stride[2];
        [i as isize - 1, j as isize - 1, k as isize - 1]
    }

    /// Iterate over every logical (non-ghost) face index.
    pub fn interior_indices(&self) -> impl Iterator<Item = usize> + '_ {
        let n = self.n;
        (0..n[2]).flat_map(move |k| {
            (0..n[1]).flat_map(move |j| {
                let base = self.at(0, j as isize, k as isize);
                base..base + n[0]
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexing_round_trips() {
        let f = StaggeredField::zeros([3, 4, 5], 1);
        assert_eq!(f.n, [3, 5, 5]);
        for (i, j, k) in [(-1, -1, -1), (0, 0, 0), (2, 5, 4), (3, 2, 5)] {
            assert_eq!(f.logical(f.at(i, j, k)), [i, j, k]);
        }
        assert_eq!(f.interior_indices().count(), 3 * 5 * 5);
    }
}
