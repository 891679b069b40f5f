//! The seed's volume-fraction forcing (seed section 3.1.4, step 2; Hager 2014): each
//! covered face velocity is blended with the rigid-body velocity by the covered volume
//! fraction alpha of its staggered control volume, `u <- (1 - alpha) u + alpha (u_p + omega
//! x r)`, so fully covered faces move rigidly and cut faces are corrected in proportion to
//! their solid content.

use super::{add_moment, IbForcing, MomentumExchange, RigidMotion};
use crate::coupling::resolved::coverage::{MacLayouts, ParticleCoverage};

/// The volume-fraction blend (scene name `volume-fraction`). Its steady state depends on
/// dt through the cut faces (they relax by alpha per step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VolumeFraction;

impl IbForcing for VolumeFraction {
    const NAME: &'static str = "volume-fraction";

    #[inline]
    fn impose(
        coverage: &ParticleCoverage,
        _layouts: &MacLayouts,
        motion: &RigidMotion,
        velocity: [&mut [f64]; 3],
        fluid_density: f64,
        h: f64,
        _radius: f64,
        _scratch: &mut Vec<f64>,
    ) -> MomentumExchange {
        impose_rigid_velocity(coverage, motion, velocity, fluid_density, h)
    }
}

/// Blend the face velocities `velocity[axis]` with the particle's rigid-body velocity
/// over its coverage and return the momentum given to the fluid.
pub fn impose_rigid_velocity(
    coverage: &ParticleCoverage,
    motion: &RigidMotion,
    velocity: [&mut [f64]; 3],
    fluid_density: f64,
    h: f64,
) -> MomentumExchange {
    let mass_per_fraction = fluid_density * h * h * h;
    let mut exchange = MomentumExchange::default();
    for (axis, field) in velocity.into_iter().enumerate() {
        for p in &coverage.faces[axis].points {
            let target = motion.velocity_at(p.offset)[axis];
            let delta = p.fraction * (target - field[p.index]);
            field[p.index] += delta;
            let dm = mass_per_fraction * delta;
            exchange.impulse[axis] += dm;
            add_moment(&mut exchange.angular_impulse, p.offset, axis, dm);
        }
    }
    exchange
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    use super::super::test_sphere_coverage as setup;

    #[test]
    fn translation_into_still_fluid_gives_rho_v_u() {
        let (grid, layouts, cov, _, radius) = setup();
        let mut u: Vec<Vec<f64>> = (0..3).map(|a| vec![0.0; layouts.faces[a].len()]).collect();
        let motion = RigidMotion {
            velocity: [0.01, -0.02, 0.005],
            angular_velocity: [0.0; 3],
        };
        let [a, b, c] = &mut u[..] else {
            unreachable!()
        };
        let ex = impose_rigid_velocity(&cov, &motion, [a, b, c], 1000.0, grid.h);
        // Into still fluid the exchanged momentum is rho_f u_p sum(alpha) h^3 = rho_f u_p V_p.
        let volume = 4.0 / 3.0 * PI * radius.powi(3);
        for d in 0..3 {
            let expected = 1000.0 * motion.velocity[d] * volume;
            assert!(
                ((ex.impulse[d] - expected) / expected).abs() < 1e-7,
                "{:?}",
                ex.impulse
            );
        }
        // A fully covered face now moves with the particle.
        let full = cov.faces[0]
            .points
            .iter()
            .find(|p| p.fraction == 1.0)
            .unwrap();
        assert_eq!(u[0][full.index], 0.01);
    }

    #[test]
    fn rotation_gives_angular_impulse_and_no_net_impulse() {
        let (grid, layouts, cov, _, radius) = setup();
        let mut u: Vec<Vec<f64>> = (0..3).map(|a| vec![0.0; layouts.faces[a].len()]).collect();
        let omega = 30.0;
        let motion = RigidMotion {
            velocity: [0.0; 3],
            angular_velocity: [0.0, 0.0, omega],
        };
        let [a, b, c] = &mut u[..] else {
            unreachable!()
        };
        let ex = impose_rigid_velocity(&cov, &motion, [a, b, c], 1000.0, grid.h);
        // Moment of inertia of the fluid sphere: (8 pi / 15) rho r^5.
        let inertia = 8.0 * PI / 15.0 * 1000.0 * radius.powi(5);
        // Cut faces sit slightly outside r (their centres lie beyond the surface), so
        // the discrete moment is within a few per cent of the continuous one at 10 cells/d.
        let lz = ex.angular_impulse[2] / (inertia * omega);
        assert!((lz - 1.0).abs() < 0.03, "{lz}");
        let scale = 1000.0 * omega * radius * radius.powi(3);
        for d in 0..3 {
            assert!(ex.impulse[d].abs() < 0.02 * scale, "{:?}", ex.impulse);
        }
        assert!(ex.angular_impulse[0].abs() < 1e-3 * inertia * omega);
    }

    #[test]
    fn imposing_twice_changes_nothing_the_second_time_on_full_faces() {
        let (grid, layouts, cov, _, _) = setup();
        let mut u: Vec<Vec<f64>> = (0..3).map(|a| vec![0.0; layouts.faces[a].len()]).collect();
        let motion = RigidMotion {
            velocity: [0.0, 0.0, -0.03],
            angular_velocity: [1.0, 2.0, 3.0],
        };
        let [a, b, c] = &mut u[..] else {
            unreachable!()
        };
        impose_rigid_velocity(&cov, &motion, [&mut *a, &mut *b, &mut *c], 1000.0, grid.h);
        let before = u.clone();
        let [a, b, c] = &mut u[..] else {
            unreachable!()
        };
        impose_rigid_velocity(&cov, &motion, [a, b, c], 1000.0, grid.h);
        for axis in 0..3 {
            for p in &cov.faces[axis].points {
                let t = motion.velocity_at(p.offset)[axis];
                let e0 = (before[axis][p.index] - t).abs();
                let e1 = (u[axis][p.index] - t).abs();
                assert!(e1 <= e0 * (1.0 - p.fraction) + 1e-15);
            }
        }
    }
}
