//! Sampling the fluid for the couplings: interpolated velocity, cell-centred
//! velocity, pressure gradient and viscous term.

use super::state::FluidSolver;

impl FluidSolver {
    /// Velocity [m/s] at point `x` [m]: trilinear interpolation of each staggered
    /// component on its own lattice (ghost values carry the boundary conditions);
    /// points outside the box are clamped to the nearest ghost.
    pub fn velocity_at(&self, x: [f64; 3]) -> [f64; 3] {
        let h = self.grid.h;
        let mut out = [0.0; 3];
        for (d, o) in out.iter_mut().enumerate() {
            let f = &self.velocity[d];
            let mut base = [0isize; 3];
            let mut frac = [0.0; 3];
            for a in 0..3 {
                // position in units of the component's lattice (face at integer along d,
                // half-integers across)
                let off = if a == d { 0.0 } else { 0.5 };
                let s = (x[a] - self.grid.origin[a]) / h - off;
                let lo = s.floor().clamp(-1.0, f.n[a] as f64 - 1.0);
                base[a] = lo as isize;
                frac[a] = (s - lo).clamp(0.0, 1.0);
            }
            let mut v = 0.0;
            for dz in 0..2 {
                for dy in 0..2 {
                    for dx in 0..2 {
                        let w = (if dx == 1 { frac[0] } else { 1.0 - frac[0] })
                            * (if dy == 1 { frac[1] } else { 1.0 - frac[1] })
                            * (if dz == 1 { frac[2] } else { 1.0 - frac[2] });
                        if w == 0.0 {
                            continue;
                        }
                        v += w * f.data[f.at(base[0] + dx, base[1] + dy, base[2] + dz)];
                    }
                }
            }
            *o = v;
        }
        out
    }

    /// Velocity at the centre of `cell` [m/s]: the mean of its two faces per component.
    pub fn cell_velocity(&self, cell: usize) -> [f64; 3] {
        let (i, j, k) = self.cell_ijk(cell);
        std::array::from_fn(|d| {
            let f = &self.velocity[d];
            let mut l = [i as isize, j as isize, k as isize];
            let a = f.data[f.at(l[0], l[1], l[2])];
            l[d] += 1;
            0.5 * (a + f.data[f.at(l[0], l[1], l[2])])
        })
    }

    fn cell_ijk(&self, cell: usize) -> (usize, usize, usize) {
        let g = &self.grid;
        (cell % g.nx, (cell / g.nx) % g.ny, cell / (g.nx * g.ny))
    }

    /// Pressure gradient at the centre of `cell` [Pa/m]: the mean of the two face
    /// gradients per axis; next to a wall or a solid face (no pressure gradient is
    /// defined across it) the one open face's gradient alone, so a wall cell of a
    /// hydrostatic fluid still has grad p = rho_f g (a zero across the wall face would
    /// halve it); one-sided to a fixed boundary pressure. Excludes the mean-velocity
    /// forcing (see `forcing_acceleration`).
    pub fn pressure_gradient(&self, cell: usize) -> [f64; 3] {
        let (i, j, k) = self.cell_ijk(cell);
        std::array::from_fn(|d| {
            let mut l = [i as isize, j as isize, k as isize];
            let g_lo = self.open_face_pressure_gradient(d, l);
            l[d] += 1;
            let g_hi = self.open_face_pressure_gradient(d, l);
            match (g_lo, g_hi) {
                (Some(a), Some(b)) => 0.5 * (a + b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => 0.0,
            }
        })
    }

    /// Viscous force density mu lap(u) = div(tau) at the centre of `cell` [N/m^3]
    /// (mean of the face Laplacians per component).
    pub fn viscous_term(&self, cell: usize) -> [f64; 3] {
        let (i, j, k) = self.cell_ijk(cell);
        let inv_h2 = 1.0 / (self.grid.h * self.grid.h);
        std::array::from_fn(|d| {
            let f = &self.velocity[d];
            let inside = &self.face_masks().inside_solid[d];
            let touch = &self.face_masks().solid_face[d];
            let mut l = [i as isize, j as isize, k as isize];
            let mut s = 0.0;
            for _ in 0..2 {
                let c = f.at(l[0], l[1], l[2]);
                if !touch[c] {
                    s += super::momentum::laplacian_at(f, inside, c, inv_h2, [true; 3]);
                }
                l[d] += 1;
            }
            0.5 * self.viscosity * s
        })
    }
}
