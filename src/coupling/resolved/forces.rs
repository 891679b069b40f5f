//! Hydrodynamic force and torque on a resolved particle, their pressure/viscous
//! split, buoyancy (seed eq 3.34), the particle Reynolds number, and the
//! resolution guard (at least 8 cells per diameter; seed section 4.3.4 after Hager 2014).
//!
//! Total force by momentum exchange with the fluid inside the particle measured from the
//! field (Kempe & Froehlich 2012, J. Comput. Phys. 231, eqs 8-9; Uhlmann 2005, eq 24):
//!   F_h = (-J + P_after - P_before) / dt,   T_h = (-L + A_after - A_before) / dt,
//! where J, L are the momentum and angular momentum the imposition gave the fluid (see
//! [`super::forcing`]) and P = rho_f h^3 sum alpha u, A = rho_f h^3 sum alpha r x u the
//! momentum and angular momentum of the fluid in the particle's volume (covered fractions
//! alpha of the MAC faces, [`fluid_momentum`]): P_before is the last step's P_after, on that
//! step's coverage (the integral over the moving volume), so the fluid and the particles
//! together conserve momentum exactly. The interior's rigid velocity then cancels between J and P_after, which is what
//! keeps a free sphere stable near and below the fluid's density; Uhlmann's rigid-body
//! approximation of the second term, rho_f V du_p/dt, is stable only above a density ratio
//! of about 1.2. A particle whose rigid motion did not change over the step (fixed, or
//! prescribed at a constant velocity) keeps a constant interior momentum: its second term
//! is zero. This is the discrete equivalent of seed eq 3.33 (the volume integral of
//! -grad p + mu lap u over the particle) plus the internal-fluid inertia.

use super::coverage::{MacLayouts, ParticleCoverage};
use super::forcing::{add_moment, MomentumExchange};
use crate::correlations::sphere_volume;
use crate::{Error, Result};

/// Fewest cells across a particle diameter (Hager 2014; seed section 4.3.4).
pub const MIN_CELLS_PER_DIAMETER: f64 = 8.0;

/// Refuse a particle resolved by fewer than [`MIN_CELLS_PER_DIAMETER`] cells.
pub fn check_resolution(particle_diameter: f64, cell_size: f64) -> Result<()> {
    crate::error::require_positive("particle diameter", particle_diameter)?;
    crate::error::require_positive("cell size", cell_size)?;
    let cells = particle_diameter / cell_size;
    if cells < MIN_CELLS_PER_DIAMETER * (1.0 - 1e-9) {
        return Err(Error::invalid(
            "cells per particle diameter (d / cell size)",
            format!("{cells:.3} (d = {particle_diameter} m, cell = {cell_size} m)"),
            ">= 8 for the resolved immersed-boundary coupling (Hager 2014, seed section 4.3.4); \
             refine the grid or use the unresolved coupling",
        ));
    }
    Ok(())
}

/// Buoyancy, seed eq 3.34: F_buoy = -(pi/6) d^3 rho_f g [N].
/// (Used when the fluid solves for the pressure without the hydrostatic part, as
/// CFDEM's cfdemSolverIB does; with gravity in the fluid it would be counted twice.)
#[inline]
pub fn buoyancy(radius: f64, fluid_density: f64, gravity: [f64; 3]) -> [f64; 3] {
    let v = sphere_volume(radius);
    [
        -v * fluid_density * gravity[0],
        -v * fluid_density * gravity[1],
        -v * fluid_density * gravity[2],
    ]
}

/// Momentum [kg m/s] and angular momentum about the particle centre [kg m^2/s] of the fluid
/// in a particle's volume.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FluidMomentum {
    pub linear: [f64; 3],
    pub angular: [f64; 3],
}

impl FluidMomentum {
    /// `self - earlier`, component by component.
    pub fn minus(&self, earlier: &FluidMomentum) -> FluidMomentum {
        FluidMomentum {
            linear: std::array::from_fn(|d| self.linear[d] - earlier.linear[d]),
            angular: std::array::from_fn(|d| self.angular[d] - earlier.angular[d]),
        }
    }
}

/// The fluid's momentum in the particle's volume from the face velocities `velocity[axis]`:
/// P = rho_f h^3 sum alpha u, A = rho_f h^3 sum alpha r x (u e_axis) over the covered faces
/// (Kempe & Froehlich 2012, eq 9: the volume integral of u over the particle).
pub fn fluid_momentum(
    coverage: &ParticleCoverage,
    velocity: [&[f64]; 3],
    fluid_density: f64,
    h: f64,
) -> FluidMomentum {
    let mass_per_fraction = fluid_density * h * h * h;
    let mut momentum = FluidMomentum::default();
    for (axis, field) in velocity.into_iter().enumerate() {
        for p in &coverage.faces[axis].points {
            let dm = mass_per_fraction * p.fraction * field[p.index];
            momentum.linear[axis] += dm;
            add_moment(&mut momentum.angular, p.offset, axis, dm);
        }
    }
    momentum
}

/// Hydrodynamic force [N] and torque [N m] on the particle from one imposition, J and L in
/// `exchange`, and the change over the step of the fluid's momentum in its volume,
/// `internal_change` (zero for a particle whose rigid motion did not change).
pub fn hydrodynamic_force(
    exchange: &MomentumExchange,
    dt: f64,
    internal_change: &FluidMomentum,
) -> ([f64; 3], [f64; 3]) {
    let mut force = [0.0; 3];
    let mut torque = [0.0; 3];
    for d in 0..3 {
        // F_h = (-J + dP) / dt, T_h = (-L + dA) / dt (Kempe & Froehlich 2012, eqs 8-9)
        force[d] = (-exchange.impulse[d] + internal_change.linear[d]) / dt;
        torque[d] = (-exchange.angular_impulse[d] + internal_change.angular[d]) / dt;
    }
    (force, torque)
}

/// Pressure part of the hydrodynamic force, the pressure term of seed eq 3.33:
/// F_p = sum over covered faces of alpha (-dp/dx_axis) h^3, with the MAC face
/// gradient (p_i - p_{i-1}) / h between the two cells the face separates.
/// Boundary faces of non-periodic directions have one cell only and are skipped.
/// For a pressure continuous across the smeared particle edge this tends to the
/// surface integral -oint p n dA. The viscous part is the rest: F_h - F_p.
pub fn pressure_force(
    coverage: &ParticleCoverage,
    layouts: &MacLayouts,
    pressure: &[f64],
) -> [f64; 3] {
    let cells = &layouts.cells;
    let h = cells.h;
    let area_times_h = h * h; // (1/h) * h^3
    let mut force = [0.0; 3];
    for (axis, (cov, layout)) in coverage.faces.iter().zip(layouts.faces.iter()).enumerate() {
        for p in &cov.points {
            let mut ijk = [p.ijk[0] as usize, p.ijk[1] as usize, p.ijk[2] as usize];
            let n = cells.period[axis];
            let upper = ijk[axis];
            if !layout.periodic[axis] && (upper == 0 || upper >= n) {
                continue;
            }
            let hi_cell = cells.idx(ijk[0], ijk[1], ijk[2]);
            ijk[axis] = (upper + n - 1) % n;
            let lo_cell = cells.idx(ijk[0], ijk[1], ijk[2]);
            force[axis] -= p.fraction * (pressure[hi_cell] - pressure[lo_cell]) * area_times_h;
        }
    }
    force
}

/// Per-particle diagnostics (issue: force split, torque, Re_p).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ParticleDiagnostics {
    /// Total hydrodynamic force (momentum exchange incl. internal fluid) [N].
    pub force: [f64; 3],
    /// Pressure part (seed eq 3.33 pressure term) [N].
    pub pressure_force: [f64; 3],
    /// Viscous part = force - pressure_force [N].
    pub viscous_force: [f64; 3],
    /// Hydrodynamic torque about the centre [N m].
    pub torque: [f64; 3],
    /// Buoyancy, seed eq 3.34 [N].
    pub buoyancy: [f64; 3],
    /// Particle Reynolds number from the slip against the given far-field velocity.
    pub reynolds: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::resolved::coverage::MacLayouts;
    use crate::fluid::Grid;
    use std::f64::consts::PI;

    #[test]
    fn resolution_guard_refuses_below_eight_cells() {
        assert!(check_resolution(8e-4, 1e-4).is_ok());
        assert!(check_resolution(5e-4, 0.5e-4 * 1.25).is_ok()); // exactly 8
        let e = check_resolution(5e-4, 1e-4).unwrap_err().to_string();
        assert!(
            e.contains("cells per particle diameter") && e.contains("5.000"),
            "{e}"
        );
        assert!(e.contains(">= 8"), "{e}");
        assert!(check_resolution(-1.0, 1e-4).is_err());
        assert!(check_resolution(1e-3, f64::NAN).is_err());
    }

    #[test]
    fn buoyancy_is_archimedes() {
        let b = buoyancy(2.5e-4, 1000.0, [0.0, 0.0, -9.81]);
        let expected = PI / 6.0 * (5e-4f64).powi(3) * 1000.0 * 9.81;
        assert!((b[2] - expected).abs() < 1e-15 * expected.max(1.0));
        assert_eq!(b[0], 0.0);
    }

    #[test]
    fn uniform_pressure_gradient_gives_archimedes_pressure_force() {
        // p = -G x: force on the body is G V in +x (exactly the -grad p integral).
        let grid = Grid::new(20, 20, 20, 1e-4, [0.0; 3]).unwrap();
        let layouts = MacLayouts::new(&grid, [false; 3]);
        let mut cov = ParticleCoverage::default();
        let r = 4.5e-4;
        cov.compute(&layouts, [1.03e-3, 0.99e-3, 1.0e-3], r);
        let g = [1234.0, -321.0, 77.0];
        let mut p = vec![0.0; grid.cells()];
        for k in 0..grid.nz {
            for j in 0..grid.ny {
                for i in 0..grid.nx {
                    let x = grid.cell_centre(i, j, k);
                    p[grid.idx(i, j, k)] = -(g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
                }
            }
        }
        let f = pressure_force(&cov, &layouts, &p);
        let v = sphere_volume(r);
        for d in 0..3 {
            assert!(((f[d] - g[d] * v) / (g[d] * v)).abs() < 1e-7, "{f:?}");
        }
    }

    #[test]
    fn the_fluid_moving_rigidly_inside_a_particle_has_its_rigid_momentum() {
        // Faces at u = U: P = rho_f V U (the covered fractions sum to V exactly); faces at
        // omega x r: A = (8 pi / 15) rho_f r^5 omega to within the cut faces' offsets.
        let grid = Grid::new(20, 20, 20, 1e-4, [0.0; 3]).unwrap();
        let layouts = MacLayouts::new(&grid, [false; 3]);
        let (centre, r) = ([1.03e-3, 0.99e-3, 1.0e-3], 4.5e-4);
        let mut cov = ParticleCoverage::default();
        cov.compute(&layouts, centre, r);
        let momentum_of = |motion: crate::coupling::resolved::RigidMotion| {
            let mut fields: Vec<Vec<f64>> =
                (0..3).map(|a| vec![0.0; layouts.faces[a].len()]).collect();
            for (axis, field) in fields.iter_mut().enumerate() {
                for p in &cov.faces[axis].points {
                    field[p.index] = motion.velocity_at(p.offset)[axis];
                }
            }
            fluid_momentum(&cov, [&fields[0], &fields[1], &fields[2]], 1000.0, grid.h)
        };
        let u = [0.01, -0.02, 0.005];
        let m = momentum_of(crate::coupling::resolved::RigidMotion {
            velocity: u,
            angular_velocity: [0.0; 3],
        });
        let mass = 1000.0 * sphere_volume(r);
        for (p, u) in m.linear.iter().zip(u) {
            assert!((p - mass * u).abs() < 1e-6 * mass * 0.02, "{m:?}");
        }
        let omega = 30.0;
        let m = momentum_of(crate::coupling::resolved::RigidMotion {
            velocity: [0.0; 3],
            angular_velocity: [0.0, 0.0, omega],
        });
        let inertia = 8.0 * PI / 15.0 * 1000.0 * r.powi(5);
        assert!(
            (m.angular[2] / (inertia * omega) - 1.0).abs() < 0.03,
            "{m:?}"
        );
        assert!(
            m.linear.iter().all(|p| p.abs() < 0.02 * mass * omega * r),
            "{m:?}"
        );
        // the force: the exchange is taken from the particle, the interior's gain given to it
        let ex = MomentumExchange {
            impulse: [1e-9, 0.0, 0.0],
            angular_impulse: [0.0; 3],
        };
        let change = FluidMomentum {
            linear: [0.0, 0.0, 3e-9],
            angular: [0.0, 2e-12, 0.0],
        };
        let (f, t) = hydrodynamic_force(&ex, 1e-3, &change);
        assert!(
            (f[0] + 1e-6).abs() < 1e-18 && (f[2] - 3e-6).abs() < 1e-18,
            "{f:?}"
        );
        assert!((t[1] - 2e-9).abs() < 1e-21, "{t:?}");
    }
}
