//! Time-step control: the velocity scale and the largest stable dt (CFL, eq 3.9; body
//! accelerations; the explicit viscous limit).

use crate::fluid::boundary::FaceBc;
use crate::fluid::parameters::{ViscousScheme, VolumeAveraging, EXPLICIT_VISCOUS_LIMIT};
use crate::fluid::FluidSolver;

impl FluidSolver {
    /// Largest velocity magnitude scale: sum over components of max |u_d|, including
    /// boundary speeds and the forcing target [m/s].
    pub fn velocity_scale(&self) -> f64 {
        let mut u = 0.0;
        for d in 0..3 {
            let f = &self.velocity[d];
            u += f
                .interior_indices()
                .fold(0.0f64, |m, c| m.max(f.data[c].abs()));
        }
        let mut boundary: f64 = self.forcing.map(|f| f.target.abs()).unwrap_or(0.0);
        for (fi, bc) in self.boundaries.faces.iter().enumerate() {
            match bc {
                FaceBc::Wall { velocity } => {
                    boundary = boundary.max(velocity.iter().map(|v| v.abs()).sum::<f64>())
                }
                FaceBc::Inlet(_) => {
                    let axis = fi / 2;
                    let f = &self.velocity[axis];
                    let at = if fi % 2 == 0 { 0 } else { f.n[axis] - 1 };
                    let mut m: f64 = 0.0;
                    for c in f.interior_indices() {
                        if f.logical(c)[axis] == at as isize {
                            m = m.max(f.data[c].abs());
                        }
                    }
                    boundary = boundary.max(m);
                }
                _ => {}
            }
        }
        u.max(boundary)
    }

    pub(super) fn max_acceleration(&self) -> f64 {
        let g = self.gravity.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut s: f64 = 0.0;
        for c in 0..self.grid.cells() {
            let a = if self.volume_averaging == VolumeAveraging::Off {
                1.0
            } else {
                self.void_fraction[c]
            };
            // the net source S - K u (K: the semi-implicit drag exchange, zero otherwise)
            let u = if self.drag_coefficient[c] != 0.0 {
                self.cell_velocity(c)
            } else {
                [0.0; 3]
            };
            let m = (0..3)
                .map(|d| (self.momentum_source[d][c] - self.drag_coefficient[c] * u[d]).powi(2))
                .sum::<f64>()
                .sqrt();
            s = s.max(m / (self.density * a));
        }
        g + s + self.forcing_acceleration.abs()
    }

    pub(super) fn min_gamma(&self) -> f64 {
        if self.volume_averaging == VolumeAveraging::ModelB {
            self.void_fraction.iter().copied().fold(1.0, f64::min)
        } else {
            1.0
        }
    }

    /// Largest stable dt [s] at Courant number `cfl` (eq 3.9 with the summed velocity
    /// components), also bounded by `sqrt(cfl h / a)` for body accelerations a and, for a
    /// forced explicit viscous scheme, by `h^2 / (16 nu)`. Infinite for a fluid at rest
    /// with no forcing.
    pub fn stable_dt(&self, cfl: f64) -> f64 {
        let h = self.grid.h;
        let u = self.velocity_scale();
        let mut dt = if u > 0.0 { cfl * h / u } else { f64::INFINITY };
        let a = self.max_acceleration();
        if a > 0.0 {
            dt = dt.min((cfl * h / a).sqrt());
        }
        let nu = self.viscosity / self.density;
        if self.numerics.viscous_scheme == ViscousScheme::Explicit && nu > 0.0 {
            dt = dt.min(EXPLICIT_VISCOUS_LIMIT * h * h * self.min_gamma() / nu);
        }
        dt
    }
}
