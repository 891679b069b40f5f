//! Diagnostics: divergence, kinetic energy, flow rate, pressure drop, wall shear.

use super::boundary::FaceBc;
use super::parameters::VolumeAveraging;
use super::state::FluidSolver;

impl FluidSolver {
    /// max |div(alpha u)| over fluid cells [1/s] (div u with volume averaging off);
    /// d(alpha)/dt is not included (see `StepReport::projection` for the step's value).
    pub fn max_divergence(&self) -> f64 {
        let g = &self.grid;
        let inv_h = 1.0 / g.h;
        let va = self.volume_averaging != VolumeAveraging::Off;
        let mut worst: f64 = 0.0;
        for k in 0..g.nz {
            for j in 0..g.ny {
                for i in 0..g.nx {
                    if self.solid()[g.idx(i, j, k)] {
                        continue;
                    }
                    let mut s = 0.0;
                    for d in 0..3 {
                        let f = &self.velocity[d];
                        let a = self.alpha_face(d);
                        let mut l = [i as isize, j as isize, k as isize];
                        let lo = f.at(l[0], l[1], l[2]);
                        l[d] += 1;
                        let hi = f.at(l[0], l[1], l[2]);
                        let (wl, wh) = if va { (a[lo], a[hi]) } else { (1.0, 1.0) };
                        s += wh * f.data[hi] - wl * f.data[lo];
                    }
                    worst = worst.max((s * inv_h).abs());
                }
            }
        }
        worst
    }

    /// Kinetic energy 1/2 rho sum |u|^2 h^3 [J] from the face values (each face
    /// carries the volume h^3, half on a non-periodic boundary face; the periodic
    /// duplicate face is not counted).
    pub fn kinetic_energy(&self) -> f64 {
        let h3 = self.grid.cell_volume();
        let mut e = 0.0;
        for d in 0..3 {
            let f = &self.velocity[d];
            let periodic = self.boundaries().periodic(d);
            for c in f.interior_indices() {
                let along = f.logical(c)[d];
                let last = (f.n[d] - 1) as isize;
                let w = if periodic {
                    if along == last {
                        0.0
                    } else {
                        1.0
                    }
                } else if along == 0 || along == last {
                    0.5
                } else {
                    1.0
                };
                e += w * f.data[c] * f.data[c];
            }
        }
        0.5 * self.density * e * h3
    }

    /// Volume flow rate [m^3/s] through the plane of faces `index` (0..=n) normal to `axis`.
    pub fn flow_rate(&self, axis: usize, index: usize) -> f64 {
        let f = &self.velocity[axis];
        let index = index.min(f.n[axis] - 1) as isize;
        let h2 = self.grid.h * self.grid.h;
        f.interior_indices()
            .filter(|&c| f.logical(c)[axis] == index)
            .map(|c| f.data[c])
            .sum::<f64>()
            * h2
    }

    /// Mean of u_axis over the free (fluid, unconstrained) faces [m/s]: the bulk velocity
    /// of a straight channel.
    pub fn bulk_velocity(&self, axis: usize) -> f64 {
        let f = &self.velocity[axis];
        let free = &self.face_masks().free[axis];
        let (mut s, mut m) = (0.0, 0usize);
        for c in f.interior_indices() {
            if free[c] {
                s += f.data[c];
                m += 1;
            }
        }
        if m == 0 {
            0.0
        } else {
            s / m as f64
        }
    }

    /// Mean pressure over the fluid cells of the plane of cells `i` (normal to x) [Pa].
    pub fn mean_pressure_x(&self, i: usize) -> f64 {
        let g = &self.grid;
        let (mut s, mut m) = (0.0, 0usize);
        for k in 0..g.nz {
            for j in 0..g.ny {
                let c = g.idx(i.min(g.nx - 1), j, k);
                if !self.solid()[c] {
                    s += self.p[c];
                    m += 1;
                }
            }
        }
        if m == 0 {
            0.0
        } else {
            s / m as f64
        }
    }

    /// Pressure drop along x [Pa]: mean pressure of the first cell plane minus that of
    /// the last, extended by half a cell at each end to the box faces, plus the
    /// mean-velocity forcing and gravity equivalent rho (G + g_x) L_x (so a periodic,
    /// forced channel reports its driving drop). For the hydraulic aperture (eq 2.14).
    pub fn pressure_drop_x(&self) -> f64 {
        let g = &self.grid;
        let lx = g.nx as f64 * g.h;
        let (p0, p1) = (self.mean_pressure_x(0), self.mean_pressure_x(g.nx - 1));
        let static_drop = if g.nx > 1 {
            (p0 - p1) * g.nx as f64 / (g.nx - 1) as f64
        } else {
            0.0
        };
        let forcing_x = if self.forcing_axis() == Some(0) {
            self.forcing_acceleration()
        } else {
            0.0
        };
        static_drop + self.density * (forcing_x + self.gravity[0]) * lx
    }

    /// Mean wall shear stress vector [Pa] on box face (axis, side) if it is a wall:
    /// mu (u_t - U_wall) / (h/2) from the first tangential velocity inside (the force per
    /// area the fluid exerts on the wall, along the flow). `None` if the face is not a wall.
    pub fn wall_shear_stress(&self, axis: usize, side: usize) -> Option<[f64; 3]> {
        let FaceBc::Wall { velocity } = self.boundaries().face(axis, side) else {
            return None;
        };
        let h = self.grid.h;
        let mut tau = [0.0; 3];
        for (d, t) in tau.iter_mut().enumerate() {
            if d == axis {
                continue;
            }
            let f = &self.velocity[d];
            let inner = if side == 0 { 0 } else { f.n[axis] as isize - 1 };
            let (mut s, mut m) = (0.0, 0usize);
            for c in f.interior_indices() {
                if f.logical(c)[axis] == inner {
                    s += f.data[c] - velocity[d];
                    m += 1;
                }
            }
            *t = self.viscosity * (s / m.max(1) as f64) / (0.5 * h);
        }
        Some(tau)
    }
}
