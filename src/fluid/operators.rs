//! Discrete operators on the fluid state that several stages share: face values of
//! the void fraction, the gamma factors of eqs 3.18-3.19, the cells beside a face,
//! face gradients of a cell field (with fixed-pressure boundary values) and the cell
//! divergence. All are methods of [`FluidSolver`] reading its state.

#![allow(clippy::needless_range_loop)] // stencil loops index several arrays by cell

use super::momentum::{FreeFace, NO_CELL};
use super::parameters::VolumeAveraging;
use super::state::FluidSolver;

impl FluidSolver {
    pub(super) fn update_alpha_faces(&mut self) {
        let mut af = std::mem::take(&mut self.alpha_face);
        self.face_average(&self.void_fraction, &mut af);
        self.alpha_face = af;
    }

    /// alpha on the faces of the previous step (for the conservative momentum update).
    pub(super) fn update_previous_alpha_faces(&mut self) {
        let mut af = std::mem::take(&mut self.alpha_face_previous);
        self.face_average(&self.void_fraction_previous, &mut af);
        self.alpha_face_previous = af;
    }

    /// Face values of the cell field `alpha` (mean of the two cells; the one cell on a
    /// non-periodic side; 1 when volume averaging is off).
    pub(super) fn face_average(&self, alpha: &[f64], out: &mut [Vec<f64>; 3]) {
        let va = self.volume_averaging != VolumeAveraging::Off;
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        for d in 0..3 {
            let f = &self.velocity[d];
            let af = &mut out[d];
            if !va {
                af.iter_mut().for_each(|a| *a = 1.0);
                continue;
            }
            for c in f.interior_indices() {
                let l = f.logical(c);
                let mut left = l;
                left[d] -= 1;
                let periodic = self.boundaries.periodic(d);
                let cell = |mut x: [isize; 3]| -> Option<usize> {
                    if periodic {
                        x[d] = x[d].rem_euclid(n[d] as isize);
                    }
                    if x[d] < 0 || x[d] >= n[d] as isize {
                        None
                    } else {
                        Some(self.grid.idx(x[0] as usize, x[1] as usize, x[2] as usize))
                    }
                };
                af[c] = match (cell(left), cell(l)) {
                    (Some(a), Some(b)) => 0.5 * (alpha[a] + alpha[b]),
                    (Some(a), None) | (None, Some(a)) => alpha[a],
                    (None, None) => 1.0,
                };
            }
        }
    }

    /// gamma of the projection's correction u -= dt grad(phi) / (rho gamma): alpha with
    /// volume averaging (both models), 1 otherwise. For Model B it is eq 3.19 divided by
    /// alpha. For Model A the predictor keeps eq 3.18's -alpha grad p^n, but the pressure
    /// increment phi acts on the fluid as -grad phi (not -alpha grad phi): the particles
    /// receive their share -V_p grad phi through the next coupling interval's
    /// -V_p grad p^(n+1), so the fluid's pressure impulse, -alpha grad p^n - grad phi, is
    /// exactly minus the particles' held -V_p grad p^n (their cell sum is (1 - alpha)
    /// grad p^n) plus a zero-sum gradient: momentum exchange exact in a periodic box,
    /// the same equation to O(dt).
    #[inline]
    pub(super) fn projection_gamma(&self, d: usize, c: usize) -> f64 {
        if self.volume_averaging == VolumeAveraging::Off {
            1.0
        } else {
            self.alpha_face[d][c]
        }
    }

    /// gamma on a face: alpha for Model B (eq 3.19 divided by alpha), 1 otherwise.
    #[inline]
    pub(super) fn gamma(&self, d: usize, c: usize) -> f64 {
        if self.volume_averaging == VolumeAveraging::ModelB {
            self.alpha_face[d][c]
        } else {
            1.0
        }
    }

    /// Cells on either side of face `l` of component `d` (None outside a non-periodic box).
    #[inline]
    pub(super) fn face_cells(&self, d: usize, l: [isize; 3]) -> (Option<usize>, Option<usize>) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        if l[d] > 0 && l[d] < n[d] as isize {
            let right = l[0] as usize + n[0] * (l[1] as usize + n[1] * l[2] as usize);
            let stride = [1, n[0], n[0] * n[1]][d];
            return (Some(right - stride), Some(right));
        }
        let periodic = self.boundaries.periodic(d);
        let cell = |mut x: [isize; 3]| -> Option<usize> {
            if periodic {
                x[d] = x[d].rem_euclid(n[d] as isize);
            }
            if x[d] < 0 || x[d] >= n[d] as isize {
                None
            } else {
                Some(self.grid.idx(x[0] as usize, x[1] as usize, x[2] as usize))
            }
        };
        let mut left = l;
        left[d] -= 1;
        (cell(left), cell(l))
    }

    /// d(field)/dx_d on face `l` of component `d` from a cell-centred field, with
    /// `boundary` values on fixed-pressure faces (zero gradient elsewhere).
    #[inline]
    pub(super) fn face_gradient(
        &self,
        d: usize,
        l: [isize; 3],
        field: &[f64],
        homogeneous: bool,
    ) -> f64 {
        let h = self.grid.h;
        match self.face_cells(d, l) {
            (Some(a), Some(b)) => (field[b] - field[a]) / h,
            (Some(a), None) => {
                let bc = self.boundaries.face(d, 1);
                if bc.fixes_pressure() {
                    let pb = if homogeneous {
                        0.0
                    } else {
                        bc.pressure_value()
                    };
                    (pb - field[a]) / (0.5 * h)
                } else {
                    0.0
                }
            }
            (None, Some(b)) => {
                let bc = self.boundaries.face(d, 0);
                if bc.fixes_pressure() {
                    let pb = if homogeneous {
                        0.0
                    } else {
                        bc.pressure_value()
                    };
                    (field[b] - pb) / (0.5 * h)
                } else {
                    0.0
                }
            }
            (None, None) => 0.0,
        }
    }

    /// d(field)/dx_d on a free face (fast path between two cells).
    #[inline]
    pub(super) fn free_face_gradient(
        &self,
        d: usize,
        ff: &FreeFace,
        field: &[f64],
        homogeneous: bool,
    ) -> f64 {
        let h = self.grid.h;
        let boundary = |side: usize| {
            let bc = self.boundaries.face(d, side);
            if bc.fixes_pressure() {
                Some(if homogeneous {
                    0.0
                } else {
                    bc.pressure_value()
                })
            } else {
                None
            }
        };
        match (ff.left, ff.right) {
            (NO_CELL, NO_CELL) => 0.0,
            (a, NO_CELL) => boundary(1).map_or(0.0, |pb| (pb - field[a]) / (0.5 * h)),
            (NO_CELL, b) => boundary(0).map_or(0.0, |pb| (field[b] - pb) / (0.5 * h)),
            (a, b) => (field[b] - field[a]) / h,
        }
    }

    /// Cell divergence into `scratch`: of `alpha u` if `weighted`, else of `u` [1/s].
    pub(super) fn cell_divergence_into_scratch(&mut self, weighted: bool) {
        let n = [self.grid.nx, self.grid.ny, self.grid.nz];
        let inv_h = 1.0 / self.grid.h;
        self.scratch.clear();
        self.scratch.resize(self.grid.cells(), 0.0);
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let c = self.grid.idx(i, j, k);
                    if self.solid[c] {
                        continue;
                    }
                    let mut s = 0.0;
                    for d in 0..3 {
                        let f = &self.velocity[d];
                        let mut l = [i as isize, j as isize, k as isize];
                        let lo = f.at(l[0], l[1], l[2]);
                        l[d] += 1;
                        let hi = f.at(l[0], l[1], l[2]);
                        let (wl, wh) = if weighted {
                            (self.alpha_face[d][lo], self.alpha_face[d][hi])
                        } else {
                            (1.0, 1.0)
                        };
                        s += wh * f.data[hi] - wl * f.data[lo];
                    }
                    self.scratch[c] = s * inv_h;
                }
            }
        }
    }

    /// Pressure gradient dp/dx_d [Pa/m] on face `l` of component `d` where one is
    /// defined: between two cells, or one-sided to a boundary that fixes the pressure;
    /// `None` on a wall-type domain side (no-slip, slip, inlet) and on faces touching
    /// a solid cell, where the momentum equation does not use a pressure gradient.
    pub(crate) fn open_face_pressure_gradient(&self, d: usize, l: [isize; 3]) -> Option<f64> {
        if self.masks.solid_face[d][self.velocity[d].at(l[0], l[1], l[2])] {
            return None;
        }
        match self.face_cells(d, l) {
            (Some(_), Some(_)) => Some(self.face_gradient(d, l, &self.p, false)),
            (Some(_), None) if self.boundaries.face(d, 1).fixes_pressure() => {
                Some(self.face_gradient(d, l, &self.p, false))
            }
            (None, Some(_)) if self.boundaries.face(d, 0).fixes_pressure() => {
                Some(self.face_gradient(d, l, &self.p, false))
            }
            _ => None,
        }
    }
}
