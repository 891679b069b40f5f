//! Interpolated (sharp) direct forcing after Fadlun et al. (2000) / Mohd-Yusof (1997):
//! the first-layer faces take a velocity reconstructed along a grid line from the surface.
//! Shared by the [`super::linear`] and [`super::quadratic`] forcings, which differ in the
//! [`WallProfile`] and in the faces the coverage lists.

use super::{add_moment, MomentumExchange, RigidMotion};
use crate::coupling::resolved::coverage::{MacLayouts, ParticleCoverage};

/// The velocity profile along the grid line from the surface to the fluid that the
/// interpolated forcing reconstructs the first-layer velocity from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallProfile {
    /// Linear through the surface and the next face out (Fadlun et al. 2000, eq 8).
    Linear,
    /// Quadratic through the surface and the next two faces out (the second-order
    /// reconstruction of Majumdar, Iaccarino & Durbin 2001 along the grid line; Gilmanov
    /// & Sotiropoulos 2005 use it along the normal). Falls back to linear where the second
    /// face is outside a non-periodic box.
    Quadratic,
}

/// Slip (velocity relative to the rigid body) at a forcing point a distance `delta`
/// outside the surface along a grid line, from the slips `slip1` and `slip2` of the next
/// faces out at `delta + h` and `delta + 2h` (the slip is zero at the surface, s = 0):
/// linear `slip1 delta / (delta + h)` (Fadlun et al. 2000, eq 8), or the quadratic
/// Lagrange interpolant through (0, 0), (delta + h, slip1), (delta + 2h, slip2) at
/// s = delta: `slip1 2 delta / (delta + h) - slip2 delta / (delta + 2h)`.
#[inline]
pub fn first_layer_slip(slip1: f64, slip2: Option<f64>, delta: f64, h: f64) -> f64 {
    match slip2 {
        // Lagrange weights l1(delta) = delta (delta - s2) / (s1 (s1 - s2)), l2 likewise.
        Some(slip2) => slip1 * 2.0 * delta / (delta + h) - slip2 * delta / (delta + 2.0 * h),
        None => slip1 * delta / (delta + h),
    }
}

/// Sharp (interpolated) direct forcing, after Fadlun et al. (2000) / Mohd-Yusof (1997):
/// faces whose position lies inside the sphere take the rigid-body velocity; listed
/// faces outside it with an inside neighbour along an axis (the first layer) take the
/// value reconstructed along that axis line from the surface (rigid-body velocity,
/// distance 0) and the next face(s) outward ([`first_layer_slip`], `profile`). Which
/// outside faces are listed is the coverage's business: with the covered faces only
/// (control volume overlapping the sphere) a first-layer face 0.5-1 h from the surface
/// is left free; [`ParticleCoverage::compute_faces_with_shell`] with a one-cell shell
/// lists every first-layer face (Fadlun et al.'s forcing points). Imposed once per step
/// after the fluid's projection, the steady state still depends on the step (with the
/// quadratic profile by up to 1 % between dt and dt/4, measured on the Stokes arrays of the
/// ib-drag benchmark); the covered fractions give the pressure force.
/// `scratch` holds the new values between the read and the write pass (reused).
#[allow(clippy::too_many_arguments)]
pub fn impose_interpolated(
    coverage: &ParticleCoverage,
    layouts: &MacLayouts,
    motion: &RigidMotion,
    velocity: [&mut [f64]; 3],
    fluid_density: f64,
    radius: f64,
    profile: WallProfile,
    scratch: &mut Vec<f64>,
) -> MomentumExchange {
    let h = layouts.cells.h;
    let mass = fluid_density * h * h * h;
    let mut exchange = MomentumExchange::default();
    for (axis, field) in velocity.into_iter().enumerate() {
        let layout = &layouts.faces[axis];
        scratch.clear();
        for p in &coverage.faces[axis].points {
            let r = p.offset;
            let dist = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            let phi = dist - radius;
            let target = motion.velocity_at(r)[axis];
            if phi <= 0.0 || dist == 0.0 {
                scratch.push(target);
                continue;
            }
            // Forcing points are outside faces with an inside neighbour along an axis
            // (Fadlun et al. 2000); among those axes take the one most aligned with the
            // normal. delta = distance from the face to the surface along that axis line.
            let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            let mut best: Option<(usize, f64, f64)> = None; // (axis, outward sign, delta)
            for d in 0..3 {
                let toward = if r[d] >= 0.0 { -1.0 } else { 1.0 };
                let mut q = r;
                q[d] += toward * h;
                if q[0] * q[0] + q[1] * q[1] + q[2] * q[2] > radius * radius {
                    continue;
                }
                let perp2 = r2 - r[d] * r[d];
                let delta = r[d].abs() - (radius * radius - perp2).max(0.0).sqrt();
                if best.is_none_or(|(b, _, _)| r[d].abs() > r[b].abs()) {
                    best = Some((d, -toward, delta.clamp(0.0, h)));
                }
            }
            let Some((dom, outward, delta)) = best else {
                scratch.push(field[p.index]);
                continue;
            };
            let step: i64 = if outward > 0.0 { 1 } else { -1 };
            let mut ijk = [p.ijk[0] as i64, p.ijk[1] as i64, p.ijk[2] as i64];
            ijk[dom] += step;
            if layout.periodic[dom] {
                ijk[dom] = ijk[dom].rem_euclid(layout.period[dom] as i64);
            } else if ijk[dom] < 0 || ijk[dom] >= layout.dims[dom] as i64 {
                scratch.push(field[p.index]);
                continue;
            }
            let neighbour = layout.idx(ijk[0] as usize, ijk[1] as usize, ijk[2] as usize);
            let mut rn = r;
            rn[dom] += outward * h;
            let neighbour_rigid = motion.velocity_at(rn)[axis];
            let slip1 = field[neighbour] - neighbour_rigid;
            // The second face outward along the same line (quadratic profile).
            let mut ijk2 = ijk;
            ijk2[dom] += step;
            let slip2 = if profile == WallProfile::Linear {
                None
            } else if layout.periodic[dom] {
                ijk2[dom] = ijk2[dom].rem_euclid(layout.period[dom] as i64);
                Some(ijk2)
            } else if ijk2[dom] < 0 || ijk2[dom] >= layout.dims[dom] as i64 {
                None
            } else {
                Some(ijk2)
            }
            .map(|q| {
                let second = layout.idx(q[0] as usize, q[1] as usize, q[2] as usize);
                let mut r2 = rn;
                r2[dom] += outward * h;
                field[second] - motion.velocity_at(r2)[axis]
            });
            let value = target + first_layer_slip(slip1, slip2, delta, h);
            scratch.push(value);
        }
        for (p, &value) in coverage.faces[axis].points.iter().zip(scratch.iter()) {
            let delta = value - field[p.index];
            field[p.index] = value;
            let dm = mass * delta;
            exchange.impulse[axis] += dm;
            add_moment(&mut exchange.angular_impulse, p.offset, axis, dm);
        }
    }
    exchange
}

#[cfg(test)]
mod tests {
    use super::*;

    use super::super::test_sphere_coverage as setup;

    #[test]
    fn first_layer_slip_is_exact_for_its_profile_order() {
        let h = 0.1;
        for delta in [0.0, 0.02, 0.05, 0.099] {
            // Linear slip a s: both profiles reproduce it.
            let lin = |s: f64| 3.0 * s;
            let l = first_layer_slip(lin(delta + h), None, delta, h);
            let q = first_layer_slip(lin(delta + h), Some(lin(delta + 2.0 * h)), delta, h);
            assert!((l - lin(delta)).abs() < 1e-12 && (q - lin(delta)).abs() < 1e-12);
            // Curved slip a s + b s^2 (e.g. a gap profile): only the quadratic one is exact;
            // the linear one under-predicts it (the body acts larger).
            let par = |s: f64| 3.0 * s - 8.0 * s * s;
            let q = first_layer_slip(par(delta + h), Some(par(delta + 2.0 * h)), delta, h);
            assert!((q - par(delta)).abs() < 1e-12, "{q} vs {}", par(delta));
            let l = first_layer_slip(par(delta + h), None, delta, h);
            assert!(delta == 0.0 || l < par(delta));
        }
    }

    #[test]
    fn the_shell_lists_every_first_layer_face_and_quadratic_forcing_sets_them() {
        let (grid, layouts, _, centre, radius) = setup();
        let h = grid.h;
        let mut cov = ParticleCoverage::default();
        cov.compute_faces_with_shell(&layouts, centre, radius, h);
        let mut covered = ParticleCoverage::default();
        covered.compute_faces(&layouts, centre, radius);
        // The shell adds zero-fraction faces only; the covered volume is unchanged.
        for axis in 0..3 {
            let v = cov.faces[axis].covered_volume(h);
            assert!((v - covered.faces[axis].covered_volume(h)).abs() < 1e-18);
            assert!(cov.faces[axis].points.len() > covered.faces[axis].points.len());
        }
        // Uniform stream past a fixed sphere: every outside face with an inside neighbour
        // along an axis is a forcing point and changes.
        let mut u: Vec<Vec<f64>> = (0..3).map(|a| vec![0.01; layouts.faces[a].len()]).collect();
        let before = u.clone();
        let motion = RigidMotion::default();
        let [a, b, c] = &mut u[..] else {
            unreachable!()
        };
        let mut scratch = Vec::new();
        impose_interpolated(
            &cov,
            &layouts,
            &motion,
            [a, b, c],
            1000.0,
            radius,
            WallProfile::Quadratic,
            &mut scratch,
        );
        let mut first_layer = 0;
        for axis in 0..3 {
            let layout = &layouts.faces[axis];
            for k in 0..layout.dims[2] {
                for j in 0..layout.dims[1] {
                    for i in 0..layout.dims[0] {
                        let x = layout.position(i, j, k);
                        let r: [f64; 3] = std::array::from_fn(|d| x[d] - centre[d]);
                        let inside =
                            |r: [f64; 3]| r.iter().map(|v| v * v).sum::<f64>() <= radius * radius;
                        let has_inside_neighbour = (0..3).any(|d| {
                            let mut q = r;
                            q[d] -= h * r[d].signum();
                            inside(q)
                        });
                        if inside(r) || !has_inside_neighbour {
                            continue;
                        }
                        first_layer += 1;
                        let idx = layout.idx(i, j, k);
                        assert_ne!(
                            u[axis][idx],
                            before[axis][idx],
                            "axis {axis} face {:?}",
                            [i, j, k]
                        );
                        // Between rest (surface) and a little over the stream (quadratic).
                        assert!(u[axis][idx].abs() < 0.02);
                    }
                }
            }
        }
        assert!(first_layer > 100);
    }
}
