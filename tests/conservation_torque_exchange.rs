//! Conservation (issue 18): the angular-momentum (torque) and momentum exchange of both
//! couplings.
//!
//! Resolved (immersed boundary, src/coupling/resolved/): the torque on each sphere equals
//! minus the angular momentum the IB forcing gave the fluid, about the sphere's centre,
//! plus the change of the angular momentum of the fluid in the sphere's volume over the
//! step, T dt = -L + A_after - A_before with A = rho_f h^3 sum alpha r x u over the faces
//! the sphere covers (covered fractions alpha; Kempe & Froehlich 2012), and likewise
//! F dt = -J + P_after - P_before, P = rho_f h^3 sum alpha u (at a sphere's first step, as
//! here, both are taken on the step's coverage, before and after the step).
//! L and J are measured here from the velocity fields alone: two identical fluids make the
//! same step, one through `IbCoupling::step` (step, imposition, projection), the other with
//! the same step and projection but no imposition; the imposition's field change is then
//! Delta = (u_ib - u_plain) + dt/rho grad(p_ib - p_plain) (the projection is linear and
//! adds -dt/rho grad phi to the faces and phi to p), and L = rho h^3 sum (x_f - c) x Delta
//! over the faces near the sphere (minimum image across the periodic seam).
//!
//! Unresolved (volume-averaged, src/coupling/unresolved/): the coupling exchanges no torque
//! (the particle force of Model A/B, eqs 3.20-3.23, is a force at the centre; the DEM's
//! external torque stays zero and a particle's spin is never changed by the fluid). What
//! it exchanges, linear momentum, balances: the particles' gain over a coupled step is the
//! fluid's loss, to round-off (`CoupledSimulation::total_momentum`, fluid plus particles at
//! the half step plus the impulse in flight).

#![allow(clippy::needless_range_loop)] // particle and axis loops index several arrays

use proppant::coupling::resolved::{
    fluid_layouts, ForcingScheme, IbCoupling, ParticleCoverage, ParticleView, RigidMotion,
};
use proppant::fluid::{Boundaries, FluidSolver, Grid};
use proppant::scene::{build, Scene};
use proptest::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

const N: usize = 32;
const H: f64 = 1.25e-4;
const RHO: f64 = 1000.0;
const MU: f64 = 1e-3;
const RADIUS: f64 = 5e-4;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A periodic fluid at rest with a divergence-free background flow u(y, z), v(x, z), w(x, y).
fn fluid(amplitudes: [f64; 3]) -> FluidSolver {
    let grid = Grid::new(N, N, N, H, [0.0; 3]).unwrap();
    let mut f = FluidSolver::new(grid, Boundaries::triply_periodic(), RHO, MU).unwrap();
    let k = 2.0 * PI / (N as f64 * H);
    f.set_velocity(|d, x| match d {
        0 => amplitudes[0] * (k * x[1] + 0.3).sin() * (k * x[2]).cos(),
        1 => amplitudes[1] * (k * x[0]).cos() * (2.0 * k * x[2] + 1.1).sin(),
        _ => amplitudes[2] * (2.0 * k * x[0] + 0.7).sin() * (k * x[1] - 0.4).cos(),
    });
    f
}

/// Position of the logical face `l` of component `d` [m].
fn face_position(d: usize, l: [isize; 3]) -> [f64; 3] {
    std::array::from_fn(|a| (l[a] as f64 + if a == d { 0.0 } else { 0.5 }) * H)
}

/// Minimum-image offset of `x` from `c` in the periodic box [m].
fn offset(x: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let period = N as f64 * H;
    std::array::from_fn(|a| {
        let r = x[a] - c[a];
        r - period * (r / period).round()
    })
}

#[derive(Debug, Clone, Copy)]
struct Sphere {
    centre: [f64; 3],
    now: RigidMotion,
    before: RigidMotion,
}

/// The worst relative mismatches of the force and of the torque balance over the spheres,
/// the largest field change left outside every sphere's neighbourhood (relative to the
/// largest change), and the smallest |L| / (|L| + |internal term|) (the share of the
/// torque that comes from the field change).
fn resolved_exchange(
    spheres: &[Sphere; 2],
    forcing: ForcingScheme,
    amplitudes: [f64; 3],
) -> (f64, f64, f64, f64) {
    let dt = 2e-4;
    let mut plain = fluid(amplitudes);
    let mut coupled = fluid(amplitudes);
    let mut ib = IbCoupling::new(&coupled);
    ib.forcing = forcing;
    ib.set_previous_motions(&[Some(spheres[0].before), Some(spheres[1].before)]);
    let position: Vec<[f64; 3]> = spheres.iter().map(|s| s.centre).collect();
    let velocity: Vec<[f64; 3]> = spheres.iter().map(|s| s.now.velocity).collect();
    let angular: Vec<[f64; 3]> = spheres.iter().map(|s| s.now.angular_velocity).collect();
    let radius = vec![RADIUS; 2];
    // the fluid's momentum and angular momentum in each sphere's volume, summed here over
    // the covered fractions of the faces (before the step and after it)
    let layouts = fluid_layouts(&coupled);
    let coverage: Vec<ParticleCoverage> = spheres
        .iter()
        .map(|s| {
            let mut c = ParticleCoverage::default();
            c.compute_faces(&layouts, s.centre, RADIUS);
            c
        })
        .collect();
    let interior = |f: &FluidSolver| -> Vec<([f64; 3], [f64; 3])> {
        let mass = RHO * H * H * H;
        coverage
            .iter()
            .map(|c| {
                let (mut linear, mut angular) = ([0.0; 3], [0.0; 3]);
                for d in 0..3 {
                    let field = f.velocity()[d].data();
                    for p in &c.faces[d].points {
                        let mut e = [0.0; 3];
                        e[d] = mass * p.fraction * field[p.index];
                        linear[d] += e[d];
                        let m = cross(p.offset, e);
                        for a in 0..3 {
                            angular[a] += m[a];
                        }
                    }
                }
                (linear, angular)
            })
            .collect()
    };
    let before = interior(&coupled);
    ib.step(
        &mut coupled,
        dt,
        ParticleView {
            position: &position,
            velocity: &velocity,
            angular_velocity: &angular,
            radius: &radius,
        },
    )
    .unwrap();
    plain.step(dt).unwrap();
    plain.project(dt).unwrap();
    let after = interior(&coupled);

    // the imposition's change of every (non-duplicate) face, and its impulse and moment
    // about each sphere's centre, from the fields alone
    let (pc, pp) = (coupled.pressure(), plain.pressure());
    let cell = |l: [isize; 3]| -> usize {
        let w = l.map(|v| v.rem_euclid(N as isize) as usize);
        w[0] + N * (w[1] + N * w[2])
    };
    let mass = RHO * H * H * H;
    let mut impulse = [[0.0; 3]; 2];
    let mut moment = [[0.0; 3]; 2];
    let (mut largest, mut outside): (f64, f64) = (0.0, 0.0);
    for d in 0..3 {
        let (fc, fp) = (&coupled.velocity()[d], &plain.velocity()[d]);
        for c in fc.interior_indices() {
            let l = fc.logical(c);
            if l[d] == N as isize {
                continue; // periodic duplicate of face 0
            }
            let mut below = l;
            below[d] -= 1;
            // u = u* - dt/rho (phi_l - phi_below) / h on every face of a periodic box
            let grad = ((pc[cell(l)] - pp[cell(l)]) - (pc[cell(below)] - pp[cell(below)])) / H;
            let change = (fc.data()[c] - fp.data()[c]) + dt / RHO * grad;
            largest = largest.max(change.abs());
            let x = face_position(d, l);
            let near = spheres.iter().position(|s| {
                let r = offset(x, s.centre);
                (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt() <= RADIUS + 3.0 * H
            });
            match near {
                Some(k) => {
                    let r = offset(x, spheres[k].centre);
                    let mut e = [0.0; 3];
                    e[d] = mass * change;
                    impulse[k][d] += mass * change;
                    let m = cross(r, e);
                    for a in 0..3 {
                        moment[k][a] += m[a];
                    }
                }
                None => outside = outside.max(change.abs()),
            }
        }
    }
    let (mut force_err, mut torque_err, mut share): (f64, f64, f64) = (0.0, 0.0, 1.0);
    for k in 0..spheres.len() {
        let diag = &ib.diagnostics[k];
        let (mut f_scale, mut t_scale, mut l_norm, mut int_norm) = (0.0f64, 0.0f64, 0.0, 0.0);
        let mut f_res = [0.0; 3];
        let mut t_res = [0.0; 3];
        for a in 0..3 {
            // F dt = -J + P_after - P_before, T dt = -L + A_after - A_before
            let f_int = after[k].0[a] - before[k].0[a];
            let t_int = after[k].1[a] - before[k].1[a];
            f_res[a] = diag.force[a] * dt - (-impulse[k][a] + f_int);
            t_res[a] = diag.torque[a] * dt - (-moment[k][a] + t_int);
            f_scale = f_scale.max(impulse[k][a].abs() + f_int.abs());
            t_scale = t_scale.max(moment[k][a].abs() + t_int.abs());
            l_norm += moment[k][a] * moment[k][a];
            int_norm += t_int * t_int;
        }
        for a in 0..3 {
            force_err = force_err.max(f_res[a].abs() / f_scale);
            torque_err = torque_err.max(t_res[a].abs() / t_scale);
        }
        let (l_norm, int_norm) = (l_norm.sqrt(), int_norm.sqrt());
        share = share.min(l_norm / (l_norm + int_norm));
    }
    (force_err, torque_err, outside / largest, share)
}

/// Bar on the torque (and force) balance relative to |L| + |internal term|: measured at
/// most 1.9e-15 over the cases (every forcing) with the rigid-body internal term of the
/// time; halving that term of the torque (src/coupling/resolved/forces.rs) gave 0.40, and a
/// moment arm off by a face offset (h/2) or a wrong sign of one axis of `r x dJ` would give
/// O(h / r) = 0.25 or O(1).
const EXCHANGE_BAR: f64 = 1e-12;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    #[test]
    fn resolved_torque_is_minus_the_fluid_angular_momentum_change(
        first in prop::array::uniform3(0.0f64..1.0),
        v in prop::array::uniform2(prop::array::uniform3(-0.02f64..0.02)),
        w in prop::array::uniform2(prop::array::uniform3(-60.0f64..60.0)),
        dv in prop::array::uniform2(prop::array::uniform3(-0.005f64..0.005)),
        dw in prop::array::uniform2(prop::array::uniform3(-20.0f64..20.0)),
        amplitudes in prop::array::uniform3(0.0f64..0.01),
    ) {
        // the first sphere anywhere within a cell of the periodic seam's corner (so its
        // faces wrap on every axis), the second half a box away
        let c0: [f64; 3] = std::array::from_fn(|a| (first[a] - 0.5) * H);
        let c1: [f64; 3] = std::array::from_fn(|a| c0[a] + 0.5 * N as f64 * H + 0.37 * H);
        let motion = |k: usize| Sphere {
            centre: if k == 0 { c0.map(|x| x.rem_euclid(N as f64 * H)) } else { c1 },
            now: RigidMotion { velocity: v[k], angular_velocity: w[k] },
            before: RigidMotion {
                velocity: std::array::from_fn(|a| v[k][a] - dv[k][a]),
                angular_velocity: std::array::from_fn(|a| w[k][a] - dw[k][a]),
            },
        };
        let spheres = [motion(0), motion(1)];
        for &forcing in ForcingScheme::ALL {
        let (force_err, torque_err, outside, share) =
            resolved_exchange(&spheres, forcing, amplitudes);
        eprintln!(
            "measured ({forcing:?}): force balance {force_err:.3e}, torque balance \
             {torque_err:.3e}, change outside the spheres {outside:.3e}, field share of T {share:.3}"
        );
        // the measurement is clean: the imposition changed nothing away from the spheres
        prop_assert!(outside <= 1e-9, "field change away from the spheres {outside:.3e}");
        // and not vacuous: the field change carries a real part of the torque
        prop_assert!(share > 0.05, "the field change is only {share:.3} of the torque");
        prop_assert!(force_err <= EXCHANGE_BAR, "force balance off by {force_err:.3e}");
        prop_assert!(torque_err <= EXCHANGE_BAR, "torque balance off by {torque_err:.3e}");
        }
    }
}

/// Six particles of 0.5 mm moving and spinning in a triply periodic box of 4 x 4 x 4 cells of
/// 1 mm, no gravity, far enough apart that none touches in the run.
fn unresolved_scene(model: &str, scheme: &str, velocities: &[[f64; 3]; 6]) -> String {
    let positions = [
        [0.6e-3, 0.7e-3, 0.8e-3],
        [2.2e-3, 1.1e-3, 3.5e-3],
        [3.7e-3, 3.1e-3, 1.4e-3],
        [1.5e-3, 2.9e-3, 2.2e-3],
        [3.0e-3, 0.2e-3, 2.9e-3],
        [0.1e-3, 3.8e-3, 3.9e-3],
    ];
    let mut groups = String::new();
    for (x, v) in positions.iter().zip(velocities) {
        groups.push_str(&format!(
            "\n[[particles]]\nmaterial = \"sand\"\ndiameter = 5e-4\nplacement = \"explicit\"\n\
             positions = [[{:e}, {:e}, {:e}]]\nvelocity = [{:e}, {:e}, {:e}]\n",
            x[0], x[1], x[2], v[0], v[1], v[2]
        ));
    }
    format!(
        r#"
name = "unresolved exchange, periodic box"
gravity = [0.0, 0.0, 0.0]

[domain]
size = [4e-3, 4e-3, 4e-3]
particle_boundary = ["periodic", "periodic", "periodic"]

[fluid]
density = 1000.0
viscosity = 3e-3
cell_size = 1e-3

[fluid.boundary]
x_min = {{ type = "periodic" }}
x_max = {{ type = "periodic" }}
y_min = {{ type = "periodic" }}
y_max = {{ type = "periodic" }}
z_min = {{ type = "periodic" }}
z_max = {{ type = "periodic" }}

[[materials]]
name = "sand"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.5
friction = 0.6
{groups}
[coupling]
type = "unresolved"
model = "{model}"
drag = "difelice"
void_fraction = "{scheme}"
interval = 20

[time]
end = 1.0
dem_dt = 1e-6
"#
    )
}

/// Bar on the drift of the total momentum against sum m |v| over the run: measured at most
/// 2.1e-14 while the particles exchanged 0.12-0.13 of sum m |v| with the fluid (the same
/// bookkeeping as tests/unresolved_coupled.rs, here through the scene driver, proptest
/// over velocities and spins, four model/scheme pairs).
const UNRESOLVED_MOMENTUM_BAR: f64 = 1e-10;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3))]

    #[test]
    fn unresolved_exchange_is_momentum_only_and_balances(
        velocities in prop::array::uniform6(prop::array::uniform3(-0.05f64..0.05)),
        spins in prop::array::uniform6(prop::array::uniform3(-300.0f64..300.0)),
    ) {
        for (model, scheme) in [("A", "divided"), ("B", "divided"), ("A", "centre"), ("B", "smoothed")] {
            let text = unresolved_scene(model, scheme, &velocities);
            let scene = Scene::from_toml_str(&text, "unresolved-exchange.toml").unwrap();
            let mut sim = build(&scene, Path::new("unresolved-exchange.toml")).unwrap();
            sim.dem_mut().unwrap().particles_mut().angular_velocity = spins.to_vec();
            let start = sim.dem().unwrap().particles().velocity.clone();
            let scale: f64 = {
                let p = sim.dem().unwrap().particles();
                (0..p.len())
                    .map(|i| {
                        let v = p.velocity[i];
                        p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
                    })
                    .sum()
            };
            // from the end of the first step, as `CoupledSimulation::total_momentum` says
            sim.step().unwrap();
            let p0 = sim.coupled_mut().unwrap().total_momentum();
            let mut worst: f64 = 0.0;
            for _ in 0..40 {
                sim.step().unwrap();
                let p = sim.coupled_mut().unwrap().total_momentum();
                for d in 0..3 {
                    worst = worst.max((p[d] - p0[d]).abs() / scale);
                }
                let particles = sim.dem().unwrap().particles();
                prop_assert_eq!(sim.dem().unwrap().pair_contact_count(), 0);
                // no torque exchange: the hook's torque stays zero, every spin as it was
                prop_assert!(particles.external_torque.iter().all(|t| *t == [0.0; 3]));
                prop_assert_eq!(&particles.angular_velocity[..], &spins[..]);
            }
            // the momentum the particles exchanged with the fluid, sum m |v - v0|
            let moved: f64 = {
                let p = sim.dem().unwrap().particles();
                (0..p.len())
                    .map(|i| {
                        let dv: [f64; 3] = std::array::from_fn(|d| p.velocity[i][d] - start[i][d]);
                        p.mass[i] * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]).sqrt()
                    })
                    .sum::<f64>()
                    / scale
            };
            eprintln!(
                "measured (Model {model}, {scheme}): momentum drift {worst:.3e} of sum m|v|, \
                 exchanged sum m|dv| {moved:.3e}"
            );
            prop_assert!(moved > 0.01, "Model {model} {scheme}: exchanged only {moved:.3e}");
            prop_assert!(
                worst <= UNRESOLVED_MOMENTUM_BAR,
                "Model {model} {scheme}: total momentum drift {worst:.3e} of sum m |v|"
            );
        }
    }
}
