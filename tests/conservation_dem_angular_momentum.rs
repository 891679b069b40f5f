//! Conservation (issue 18): total angular momentum L = sum (r x m v + I omega) and linear
//! momentum of Hertz-Mindlin pair contacts with Coulomb friction and rolling resistance,
//! through oblique collisions of several spheres of unequal radii; no walls, no gravity.
//!
//! Why L is conserved to round-off: a contact's force on i is F = F_n n + F_t and on j -F;
//! the tangential torques use the arms cr = r - delta/2 from each centre to the contact
//! point in the middle of the overlap (src/dem/step/pair_forces.rs), so with
//! cr_i + cr_j = |x_i - x_j| their moments and the pair's orbital moment
//! (x_i - x_j) x F sum to (x_i - x_j) x F_n n = 0; the rolling torque acts with opposite
//! signs on the two partners. Velocity Verlet keeps L of the synchronised states exactly:
//! each half kick adds dt/2 sum (x x F + tau) = 0 at fixed x, and the drift leaves
//! x x m v unchanged (Hairer, Lubich & Wanner 2003, section IV.1).

#![allow(clippy::needless_range_loop)] // particle and axis loops index several arrays

use proppant::dem::{
    Boundary, DampingVelocity, DemParameters, DemSystem, Domain, Interaction, Material,
    MaterialTable, ParticleInit, RollingResistance, TimeStep,
};
use proptest::prelude::*;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Total angular momentum about the fixed point `c` [kg m^2/s], and the sum of the
/// magnitudes of its terms (the scale its round-off is measured against).
fn angular_momentum(dem: &DemSystem, c: [f64; 3]) -> ([f64; 3], f64) {
    let p = dem.particles();
    let mut l = [0.0; 3];
    let mut scale = 0.0;
    for i in 0..p.len() {
        let r = [
            p.position[i][0] - c[0],
            p.position[i][1] - c[1],
            p.position[i][2] - c[2],
        ];
        let mv = p.velocity[i].map(|v| v * p.mass[i]);
        let orbital = cross(r, mv);
        let spin = p.angular_velocity[i].map(|w| w * p.inertia[i]);
        for d in 0..3 {
            l[d] += orbital[d] + spin[d];
        }
        scale += norm(r) * norm(mv) + norm(spin);
    }
    (l, scale)
}

/// The case: four spheres thrown at a fifth at the origin, each off-centre by the impact
/// parameter `offsets[k]` (a fraction of the radius sum, along two axes normal to its
/// path), all spinning; they collide obliquely, several at once, and fly apart.
#[derive(Debug, Clone)]
struct Case {
    offsets: [[f64; 2]; 4],
    spins: [[f64; 3]; 5],
    speed: f64,
    friction: f64,
    rolling_friction: f64,
    restitution: f64,
    rolling: bool,
    half_step_damping: bool,
}

/// Largest relative change of L (against the sum of the magnitudes of its terms) and of
/// the linear momentum (against sum m |v|), and how much spin the contacts exchanged
/// (sum |I delta omega| / L scale), for one case.
fn run(case: &Case) -> (f64, f64, f64, usize, u64) {
    let mat = Material::new(2600.0, 5e6, 0.3).unwrap();
    let table = MaterialTable::single(
        mat,
        Interaction::new(case.restitution, case.friction, case.rolling_friction).unwrap(),
    );
    let params = DemParameters::default()
        .with_gravity([0.0; 3])
        .with_time_step(TimeStep::Auto)
        .with_impact_speed(2.0 * case.speed)
        .with_rolling_resistance(if case.rolling {
            RollingResistance::ConstantTorque
        } else {
            RollingResistance::Off
        })
        .with_damping_velocity(if case.half_step_damping {
            DampingVelocity::HalfStep
        } else {
            DampingVelocity::Predicted
        });
    let domain = Domain::new([-0.01; 3], [0.01; 3], [Boundary::Open; 3]).unwrap();
    let mut dem = DemSystem::new(table, domain, params).unwrap();
    // unequal radii: the contact arms r - delta/2 differ between the partners
    let radii = [2.5e-4, 2.0e-4, 3.0e-4, 2.2e-4, 2.8e-4];
    let centre_r = radii[0];
    dem.add_particle(ParticleInit::at([0.0; 3], centre_r, 0).with_angular_velocity(case.spins[0]))
        .unwrap();
    // directions of approach (a tetrahedron) and two normals to each
    let s = 1.0 / 3f64.sqrt();
    let dirs = [[s, s, s], [s, -s, -s], [-s, s, -s], [-s, -s, s]];
    for k in 0..4 {
        let e = dirs[k];
        let a = {
            let t = cross(e, [1.0, 0.0, 0.0]);
            let n = norm(t);
            t.map(|x| x / n)
        };
        let b = cross(e, a);
        let rk = radii[k + 1];
        let reach = centre_r + rk;
        // start 0.6 R_k clear of the central sphere along the path, offset sideways
        let along = reach
            * (1.0 - (case.offsets[k][0].powi(2) + case.offsets[k][1].powi(2)))
                .max(0.0)
                .sqrt()
            + 0.6 * rk
            + 0.5 * reach;
        let x: [f64; 3] = std::array::from_fn(|d| {
            along * e[d] + reach * (case.offsets[k][0] * a[d] + case.offsets[k][1] * b[d])
        });
        let v = e.map(|c| -case.speed * c);
        dem.add_particle(
            ParticleInit::at(x, rk, 0)
                .with_velocity(v)
                .with_angular_velocity(case.spins[k + 1]),
        )
        .unwrap();
    }
    let p0 = dem.particles().linear_momentum();
    let spin0: Vec<[f64; 3]> = dem.particles().angular_velocity.clone();
    let centre_of_mass = {
        let p = dem.particles();
        let m: f64 = p.mass.iter().sum();
        std::array::from_fn(|d| {
            (0..p.len())
                .map(|i| p.mass[i] * p.position[i][d])
                .sum::<f64>()
                / m
        })
    };
    let (l0, mut scale) = angular_momentum(&dem, centre_of_mass);
    let momentum_scale: f64 = {
        let p = dem.particles();
        (0..p.len()).map(|i| p.mass[i] * norm(p.velocity[i])).sum()
    };
    // the spheres travel 1.5 radius sums to the centre and as far out again
    let t_end = 6.0 * centre_r / case.speed;
    let mut worst_l: f64 = 0.0;
    let mut worst_p: f64 = 0.0;
    let mut contacts_seen = 0;
    while dem.time() < t_end {
        dem.step().unwrap();
        contacts_seen = contacts_seen.max(dem.pair_contact_count());
        let (l, s) = angular_momentum(&dem, centre_of_mass);
        scale = scale.max(s);
        let dl = norm([l[0] - l0[0], l[1] - l0[1], l[2] - l0[2]]);
        worst_l = worst_l.max(dl);
        let p = dem.particles().linear_momentum();
        let dp = norm([p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]]);
        worst_p = worst_p.max(dp / momentum_scale);
    }
    let p = dem.particles();
    let exchanged: f64 = (0..p.len())
        .map(|i| {
            p.inertia[i]
                * norm([
                    p.angular_velocity[i][0] - spin0[i][0],
                    p.angular_velocity[i][1] - spin0[i][1],
                    p.angular_velocity[i][2] - spin0[i][2],
                ])
        })
        .sum();
    (
        worst_l / scale,
        worst_p,
        exchanged / scale,
        contacts_seen,
        dem.step_count(),
    )
}

/// Round-off bar on |L(t) - L(0)| against the sum of the magnitudes of L's terms: measured
/// at most 1.4e-13 over 48 cases of 3 000 - 30 000 steps (round-off accumulated step by
/// step), so 1e-11 is round-off with a margin of 70; an arm of r instead of r - delta/2
/// leaves delta n x F_t per contact: measured 3.6e-5 (arms set to r in pair_forces.rs, the
/// case shrunk by proptest to head-on impacts without spin).
const L_BAR: f64 = 1e-11;
/// Round-off bar on the linear momentum against sum m |v| (measured at most 8e-16).
const P_BAR: f64 = 1e-13;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    #[test]
    fn pair_contacts_conserve_angular_momentum(
        offsets in prop::array::uniform4(prop::array::uniform2(-0.7f64..0.7)),
        spins in prop::array::uniform5(prop::array::uniform3(-400.0f64..400.0)),
        speed in 0.1f64..0.5,
        friction in 0.05f64..1.0,
        rolling_friction in 0.0f64..0.3,
        restitution in 0.3f64..0.95,
        rolling in any::<bool>(),
        half_step_damping in any::<bool>(),
    ) {
        let case = Case {
            offsets, spins, speed, friction, rolling_friction, restitution, rolling,
            half_step_damping,
        };
        let (dl, dp, exchanged, contacts, steps) = run(&case);
        // the property is not vacuous: spheres touched and friction exchanged spin
        prop_assert!(contacts >= 1, "no contact in {case:?}");
        prop_assert!(exchanged > 1e-3, "spin exchanged {exchanged:.3e} of the L scale in {case:?}");
        eprintln!("measured: dL {dl:.3e} dP {dp:.3e} spin exchanged {exchanged:.3e} contacts {contacts} steps {steps}");
        prop_assert!(dl <= L_BAR, "angular momentum drift {dl:.3e} of its scale in {case:?}");
        prop_assert!(dp <= P_BAR, "linear momentum drift {dp:.3e} in {case:?}");
    }
}
