//! Momentum stencils on the MAC grid: ghost values from the boundary conditions,
//! the second-order central advection term div(u u) (Harlow & Welch 1965
//! staggered form), and the 7-point vector Laplacian. Solid cells act as no-slip
//! walls through the face they share with a fluid cell: a tangential neighbour
//! face lying inside the solid takes the mirror value -u (wall half-way), and
//! every face of a solid cell holds u = 0.

use super::boundary::{tangential_axes, Boundaries, Face, FaceBc};
use super::field::StaggeredField;
use super::Grid;

/// No cell on this side of a face (outside a non-periodic box).
pub const NO_CELL: usize = usize::MAX;

/// A free (unknown) face: its padded index and the cells on either side
/// ([`NO_CELL`] outside the box; wrapped on periodic axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FreeFace {
    pub c: usize,
    pub left: usize,
    pub right: usize,
}

/// Per-component face classification derived from the boundaries and the mask.
#[derive(Debug, Clone)]
pub struct FaceMasks {
    /// The free faces of each component, in storage order.
    pub(in crate::fluid) free_faces: [Vec<FreeFace>; 3],
    /// Face value is an unknown of the momentum equation (interior, fluid on both sides,
    /// not a prescribed boundary value, not a periodic duplicate).
    pub(in crate::fluid) free: [Vec<bool>; 3],
    /// Face lies inside the solid (solid cells on both sides; or a boundary face of a solid cell).
    pub(in crate::fluid) inside_solid: [Vec<bool>; 3],
    /// Face touches a solid cell (its value is 0).
    pub(in crate::fluid) solid_face: [Vec<bool>; 3],
}

impl FaceMasks {
    /// Classify the faces of `fields` from the boundaries and the solid-cell mask.
    pub fn new(
        grid: &Grid,
        bcs: &Boundaries,
        solid: &[bool],
        fields: &[StaggeredField; 3],
    ) -> Self {
        let n = [grid.nx, grid.ny, grid.nz];
        let cell_solid = |c: [isize; 3]| -> Option<bool> {
            if (0..3).any(|a| c[a] < 0 || c[a] >= n[a] as isize) {
                None
            } else {
                Some(solid[grid.idx(c[0] as usize, c[1] as usize, c[2] as usize)])
            }
        };
        let mk = |d: usize| {
            let f = &fields[d];
            let len = f.data.len();
            let mut free = vec![false; len];
            let mut inside = vec![false; len];
            let mut touch = vec![false; len];
            let mut list = Vec::new();
            for c in f.interior_indices() {
                let l = f.logical(c);
                let mut left = l;
                left[d] -= 1;
                let right = l;
                // periodic: the left cell of face 0 is the last cell
                let wrap = |mut cc: [isize; 3]| {
                    if bcs.periodic(d) {
                        cc[d] = cc[d].rem_euclid(n[d] as isize);
                    }
                    cc
                };
                let sl = cell_solid(wrap(left));
                let sr = cell_solid(wrap(right));
                let (a, b) = (sl.unwrap_or(false), sr.unwrap_or(false));
                let at_min = l[d] == 0;
                let at_max = l[d] == n[d] as isize;
                let boundary = !bcs.periodic(d) && (at_min || at_max);
                touch[c] = a || b;
                inside[c] = match (sl, sr) {
                    (Some(x), Some(y)) => x && y,
                    (None, Some(y)) | (Some(y), None) => y,
                    (None, None) => false,
                };
                let duplicate = bcs.periodic(d) && at_max;
                let prescribed = boundary
                    && bcs
                        .face(d, if at_min { 0 } else { 1 })
                        .fixes_normal_velocity();
                free[c] = !duplicate && !prescribed && !touch[c];
                if free[c] {
                    let index = |cc: [isize; 3]| -> usize {
                        let cc = wrap(cc);
                        if (0..3).any(|a| cc[a] < 0 || cc[a] >= n[a] as isize) {
                            NO_CELL
                        } else {
                            grid.idx(cc[0] as usize, cc[1] as usize, cc[2] as usize)
                        }
                    };
                    list.push(FreeFace {
                        c,
                        left: index(left),
                        right: index(right),
                    });
                }
            }
            (free, inside, touch, list)
        };
        let (f0, i0, t0, l0) = mk(0);
        let (f1, i1, t1, l1) = mk(1);
        let (f2, i2, t2, l2) = mk(2);
        Self {
            free_faces: [l0, l1, l2],
            free: [f0, f1, f2],
            inside_solid: [i0, i1, i2],
            solid_face: [t0, t1, t2],
        }
    }

    /// The free faces of each component, in storage order.
    pub fn free_faces(&self) -> &[Vec<FreeFace>; 3] {
        &self.free_faces
    }

    /// Per component and padded face index: the face value is an unknown.
    pub fn free(&self) -> &[Vec<bool>; 3] {
        &self.free
    }

    /// Per component and padded face index: the face lies inside the solid.
    pub fn inside_solid(&self) -> &[Vec<bool>; 3] {
        &self.inside_solid
    }

    /// Per component and padded face index: the face touches a solid cell (value 0).
    pub fn solid_face(&self) -> &[Vec<bool>; 3] {
        &self.solid_face
    }
}

/// Fill the ghost layer of component `f` (and its prescribed boundary faces) from the
/// boundary conditions. `homogeneous`: the same conditions with zero wall, inlet and
/// ghost data (for correction fields).
pub fn fill_ghosts(f: &mut StaggeredField, grid: &Grid, bcs: &Boundaries, homogeneous: bool) {
    fill_ghosts_axes(f, grid, bcs, homogeneous, [true; 3]);
}

/// [`fill_ghosts`] across the faces normal to the `axes` flagged true only.
pub fn fill_ghosts_axes(
    f: &mut StaggeredField,
    grid: &Grid,
    bcs: &Boundaries,
    homogeneous: bool,
    axes: [bool; 3],
) {
    let d = f.axis;
    let n = f.n;
    let cells = [grid.nx, grid.ny, grid.nz];
    for e in 0..3 {
        if !axes[e] {
            continue;
        }
        let (o1, o2) = tangential_axes(e);
        let se = f.stride[e] as isize;
        for b in -1..=n[o2] as isize {
            for a in -1..=n[o1] as isize {
                let mut l = [0isize; 3];
                l[o1] = a;
                l[o2] = b;
                // tangential cell indices of the boundary cell, for inlet profiles
                let t = |axis: usize| -> usize {
                    let v = l[axis].clamp(0, cells[axis] as isize - 1);
                    v as usize
                };
                let (t1, t2) = (t(o1), t(o2));
                if bcs.periodic(e) {
                    let m = if e == d { n[e] - 1 } else { n[e] } as isize;
                    // logical 0..m-1 are the unknowns; ghost -1 = m-1; m (.. n[e]) wrap
                    l[e] = 0;
                    let first = f.at(l[0], l[1], l[2]) as isize;
                    let at = |p: isize| (first + p * se) as usize;
                    if e == d {
                        f.data[at(m)] = f.data[at(0)];
                        f.data[at(m + 1)] = f.data[at(1 % m.max(1))];
                        f.data[at(-1)] = f.data[at(m - 1)];
                    } else {
                        f.data[at(m)] = f.data[at(0)];
                        f.data[at(-1)] = f.data[at(m - 1)];
                    }
                    continue;
                }
                for side in 0..2 {
                    let face = Face::of(e, side);
                    let bc = bcs.face(e, side);
                    l[e] = 0;
                    let first = f.at(l[0], l[1], l[2]) as isize;
                    let at = |p: isize| (first + p * se) as usize;
                    if e == d {
                        // normal component: boundary face at 0 / n[e]-1, ghost beyond
                        let (bf, gh, inner) = if side == 0 {
                            (0, -1, 1)
                        } else {
                            (n[e] as isize - 1, n[e] as isize, n[e] as isize - 2)
                        };
                        let _ = inner;
                        match bc {
                            FaceBc::Wall { .. } | FaceBc::Slip => {
                                f.data[at(bf)] = 0.0;
                                f.data[at(gh)] = 0.0;
                            }
                            FaceBc::Inlet(_) => {
                                let v = if homogeneous {
                                    0.0
                                } else {
                                    bcs.inlet_velocity(grid, face, t1, t2)[d]
                                };
                                f.data[at(bf)] = v;
                                f.data[at(gh)] = v;
                            }
                            FaceBc::Outlet | FaceBc::FixedPressure(_) => {
                                f.data[at(gh)] = f.data[at(bf)];
                            }
                            FaceBc::Periodic => {}
                        }
                    } else {
                        // tangential component: ghost cell row beyond the boundary
                        let (inner, gh) = if side == 0 {
                            (0, -1)
                        } else {
                            (n[e] as isize - 1, n[e] as isize)
                        };
                        let vi = f.data[at(inner)];
                        let wall_value = |u_t: f64| if homogeneous { -vi } else { 2.0 * u_t - vi };
                        let g = match bc {
                            FaceBc::Wall { velocity } => wall_value(velocity[d]),
                            FaceBc::Inlet(_) => {
                                // tangential inflow, averaged over the two cells the face joins
                                let lo = (l[d] - 1).clamp(0, cells[d] as isize - 1) as usize;
                                let hi = l[d].clamp(0, cells[d] as isize - 1) as usize;
                                let sample = |c: usize| {
                                    let mut tt = [t1, t2];
                                    if o1 == d {
                                        tt[0] = c;
                                    } else {
                                        tt[1] = c;
                                    }
                                    bcs.inlet_velocity(grid, face, tt[0], tt[1])[d]
                                };
                                wall_value(0.5 * (sample(lo) + sample(hi)))
                            }
                            FaceBc::Slip | FaceBc::Outlet | FaceBc::FixedPressure(_) => vi,
                            FaceBc::Periodic => vi,
                        };
                        f.data[at(gh)] = g;
                    }
                }
            }
        }
    }
}

/// Value of neighbour face `nb` seen from face `c`: the mirror `-u[c]` inside a solid.
#[inline(always)]
fn nbv(u: &[f64], inside: &[bool], c: usize, nb: usize) -> f64 {
    if inside[nb] {
        -u[c]
    } else {
        u[nb]
    }
}

/// Vector Laplacian of component `f` at padded index `c` [1/m^2 x value], over the
/// `active` axes (a periodic axis of one cell contributes exactly zero and is skipped).
#[inline(always)]
pub fn laplacian_at(
    f: &StaggeredField,
    inside: &[bool],
    c: usize,
    inv_h2: f64,
    active: [bool; 3],
) -> f64 {
    let u = &f.data;
    let mut s = 0.0;
    for (e, &on) in active.iter().enumerate() {
        if on {
            let st = f.stride[e];
            s += nbv(u, inside, c, c + st) + nbv(u, inside, c, c - st) - 2.0 * u[c];
        }
    }
    s * inv_h2
}

/// `out[c] = div(u u_d)` at every free face of component `d` (central, second order).
pub fn advection(
    vel: &[StaggeredField; 3],
    d: usize,
    masks: &FaceMasks,
    h: f64,
    active: [bool; 3],
    out: &mut StaggeredField,
) {
    advection_by(vel, vel, d, masks, h, active, out);
}

/// `out[c] = div(t u_d)` at every free face of component `d`: u_d transported by the
/// face field `transport` (central, second order, flux form, so the sum over the faces
/// telescopes). `transport = vel` is [`advection`]; `transport = alpha_f u` gives the
/// volume-averaged div(alpha_f u u_d) of eqs 3.18-3.19.
pub fn advection_by(
    transport: &[StaggeredField; 3],
    vel: &[StaggeredField; 3],
    d: usize,
    masks: &FaceMasks,
    h: f64,
    active: [bool; 3],
    out: &mut StaggeredField,
) {
    let td = &transport[d].data;
    let fd = &vel[d];
    let ud = &fd.data;
    let free = &masks.free[d];
    let inside = &masks.inside_solid[d];
    let inv_h = 1.0 / h;
    let (e1, e2) = tangential_axes(d);
    let n = fd.n;
    let sd = fd.stride[d];
    for k in 0..n[2] as isize {
        for j in 0..n[1] as isize {
            let base = fd.at(0, j, k);
            let base1 = vel[e1].at(0, j, k);
            let base2 = vel[e2].at(0, j, k);
            for i in 0..n[0] {
                let c = base + i;
                if !free[c] {
                    continue;
                }
                // d(u_d u_d)/dx_d from cell-centred values
                let up = 0.5 * (ud[c] + ud[c + sd]);
                let um = 0.5 * (ud[c - sd] + ud[c]);
                let tp = 0.5 * (td[c] + td[c + sd]);
                let tm = 0.5 * (td[c - sd] + td[c]);
                let mut flux = tp * up - tm * um;
                for (e, be) in [(e1, base1), (e2, base2)] {
                    if !active[e] {
                        continue; // periodic axis of one cell: the two fluxes are equal
                    }
                    let fe = &transport[e];
                    let ue = &fe.data;
                    let ce = be + i;
                    let (se_e, sd_e) = (fe.stride[e], fe.stride[d]);
                    // transporting velocity u_e on the two edges normal to e
                    let ve_up = 0.5 * (ue[ce + se_e] + ue[ce + se_e - sd_e]);
                    let ve_lo = 0.5 * (ue[ce] + ue[ce - sd_e]);
                    let s = fd.stride[e];
                    let ud_up = 0.5 * (ud[c] + nbv(ud, inside, c, c + s));
                    let ud_lo = 0.5 * (nbv(ud, inside, c, c - s) + ud[c]);
                    flux += ve_up * ud_up - ve_lo * ud_lo;
                }
                out.data[c] = flux * inv_h;
            }
        }
    }
}
