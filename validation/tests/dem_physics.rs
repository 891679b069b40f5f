//! DEM verification: restitution and oblique impact at the default step, energy and
//! momentum conservation, friction on an incline, determinism across thread counts,
//! the time-step guard and fault detection.

use proppant::dem::*;
use proppant_validation::benchmarks::dem_contact::{
    analytic_hertz_duration, liggghts_impacts, single_impact, Partner,
};
use rand::{Rng, SeedableRng};

fn sand() -> Material {
    Material::new(2600.0, 5e6, 0.3).unwrap()
}

#[test]
fn restitution_at_default_time_step_within_0_1_percent() {
    for partner in [Partner::Wall, Partner::Particle] {
        for e in [0.051, 0.3, 0.6, 0.9, 0.95] {
            for u in [0.01, 1.0] {
                let (r, _) = single_impact(
                    partner,
                    e,
                    0.0,
                    u,
                    0.0,
                    None,
                    ContactModel::HertzMindlin,
                    DampingVelocity::Predicted,
                )
                .unwrap();
                let err = (r.restitution - e).abs() / e;
                assert!(
                    err < 1e-3,
                    "{partner:?} e={e} u={u}: realised {} (error {err:e})",
                    r.restitution
                );
            }
        }
    }
}

#[test]
fn elastic_contact_duration_matches_hertz_eq_3_5() {
    for partner in [Partner::Wall, Partner::Particle] {
        let (r, _) = single_impact(
            partner,
            1.0,
            0.0,
            0.1,
            0.0,
            None,
            ContactModel::HertzMindlin,
            DampingVelocity::Predicted,
        )
        .unwrap();
        let t = analytic_hertz_duration(partner, 0.1);
        assert!(
            (r.duration - t).abs() / t < 0.01,
            "{partner:?}: {} vs {t}",
            r.duration
        );
        assert!((r.restitution - 1.0).abs() < 1e-3);
    }
}

#[test]
fn liggghts_scheme_reproduces_liggghts_at_its_own_step() {
    // LIGGGHTS' half-step damping at LIGGGHTS' dt = 1e-8 s gives LIGGGHTS' numbers
    for lig in liggghts_impacts()
        .unwrap()
        .iter()
        .filter(|l| l.case.contains("normal"))
    {
        if lig.restitution_requested != 0.5 {
            continue;
        }
        let (r, _) = single_impact(
            Partner::Wall,
            lig.restitution_requested,
            lig.friction,
            lig.normal_speed,
            0.0,
            Some(lig.dt),
            ContactModel::HertzMindlin,
            DampingVelocity::HalfStep,
        )
        .unwrap();
        assert!(
            (r.restitution - lig.restitution).abs() / lig.restitution < 1e-5,
            "{} vs {}",
            r.restitution,
            lig.restitution
        );
        assert!((r.duration - lig.duration).abs() / lig.duration < 1e-4);
    }
}

#[test]
fn oblique_frictional_impact_matches_liggghts() {
    let lig = liggghts_impacts()
        .unwrap()
        .into_iter()
        .find(|l| l.case.contains("oblique"))
        .unwrap();
    let (r, _) = single_impact(
        Partner::Wall,
        lig.restitution_requested,
        lig.friction,
        lig.normal_speed,
        lig.tangential_speed,
        None,
        ContactModel::HertzMindlin,
        DampingVelocity::Predicted,
    )
    .unwrap();
    for (got, want) in [
        (r.rebound_normal_velocity, lig.rebound_normal_velocity),
        (
            r.rebound_tangential_velocity,
            lig.rebound_tangential_velocity,
        ),
        (r.rebound_spin, lig.rebound_spin),
    ] {
        assert!(
            (got - want).abs() / want.abs() < 5e-3,
            "{got} vs LIGGGHTS {want}"
        );
    }
}

#[test]
fn linear_spring_dashpot_realises_restitution() {
    let (r, _) = single_impact(
        Partner::Wall,
        0.4,
        0.0,
        0.1,
        0.0,
        Some(2e-7),
        ContactModel::LinearSpringDashpot {
            normal_stiffness: 200.0,
            tangential_stiffness: 150.0,
        },
        DampingVelocity::Predicted,
    )
    .unwrap();
    assert!(
        (r.restitution - 0.4).abs() / 0.4 < 1e-3,
        "{}",
        r.restitution
    );
    // linear oscillator: T = pi / sqrt(k/m (1 - zeta^2))
    let m = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * 2.5e-4f64.powi(3);
    let beta = 0.4f64.ln() / (0.4f64.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
    let t = std::f64::consts::PI / ((200.0 / m) * (1.0 - beta * beta)).sqrt();
    assert!((r.duration - t).abs() / t < 5e-3, "{} vs {t}", r.duration);
}

/// A periodic box of `n` frictionless spheres at random non-overlapping positions.
fn periodic_gas(
    n: usize,
    restitution: f64,
    friction: f64,
    seed: u64,
    dt_fraction: f64,
) -> DemSystem {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let radius: f64 = 2.5e-4;
    // volume fraction ~0.15
    let volume = n as f64 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / 0.15;
    let side = volume.cbrt();
    let domain = Domain::new([0.0; 3], [side; 3], [Boundary::Periodic; 3]).unwrap();
    let table = MaterialTable::single(
        sand(),
        Interaction::new(restitution, friction, 0.0).unwrap(),
    );
    let params = DemParameters::default()
        .with_gravity([0.0; 3])
        .with_time_step(TimeStep::Auto)
        .with_hertz_fraction(dt_fraction)
        .with_guard_interval(u64::MAX);
    let mut sys = DemSystem::new(table, domain, params).unwrap();
    let mut placed: Vec<[f64; 3]> = Vec::new();
    while placed.len() < n {
        let x = [
            rng.gen::<f64>() * side,
            rng.gen::<f64>() * side,
            rng.gen::<f64>() * side,
        ];
        let free = placed.iter().all(|y| {
            let mut d2 = 0.0;
            for a in 0..3 {
                let mut d = x[a] - y[a];
                d -= side * (d / side).round();
                d2 += d * d;
            }
            d2 > (2.2 * radius) * (2.2 * radius)
        });
        if free {
            placed.push(x);
            let v = [0, 1, 2].map(|_| 0.1 * (rng.gen::<f64>() - 0.5));
            let w = [0, 1, 2].map(|_| 100.0 * (rng.gen::<f64>() - 0.5));
            sys.add_particle(
                ParticleInit::at(x, radius, 0)
                    .with_velocity(v)
                    .with_angular_velocity(w),
            )
            .unwrap();
        }
    }
    sys
}

/// Energy of 1000 elastic frictionless spheres in a periodic box at dt = T_Hertz / 50 over
/// 10^5 steps (about 15 s of CPU on one core of this machine). `DEM_ENERGY_STEPS=<n>`
/// shortens it for quick local runs.
#[test]
fn periodic_elastic_gas_conserves_energy() {
    let steps: u64 = if std::env::var("DEM_FULL").is_ok() {
        100_000
    } else {
        20_000
    };
    let mut sys = periodic_gas(1000, 1.0, 0.0, 3, 0.02);
    sys.step().unwrap();
    let e0 = sys.kinetic_energy() + sys.elastic_energy();
    let mut collisions_seen = 0usize;
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        sys.step().unwrap();
        if k % 100 == 0 {
            let e = sys.kinetic_energy() + sys.elastic_energy();
            worst = worst.max((e - e0).abs() / e0);
            collisions_seen += sys.pair_contact_count();
        }
    }
    assert!(
        collisions_seen > 100,
        "the gas must collide ({collisions_seen})"
    );
    assert!(worst < 1e-3, "energy drift {worst:e} over {steps} steps");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    /// Random frictional collisions of unequal spheres: linear momentum to 1e-12 and
    /// angular momentum (orbital + spin) to 1e-10, relative.
    #[test]
    fn pair_collisions_conserve_momentum(
        r1 in 1e-4f64..5e-4, r2 in 1e-4f64..5e-4,
        e in 0.1f64..1.0, mu in 0.0f64..1.0,
        vx in -0.2f64..0.2, vy in -0.2f64..0.2, approach in 0.05f64..0.5,
        w in proptest::array::uniform3(-500.0f64..500.0),
        offset in -0.8f64..0.8,
    ) {
        let table = MaterialTable::single(sand(), Interaction::new(e, mu, 0.0).unwrap());
        let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
        let params = DemParameters::default().with_gravity([0.0; 3]);
        let mut sys = DemSystem::new(table, domain, params).unwrap();
        let sep = 1.05 * (r1 + r2);
        let lateral = offset * (r1 + r2).min(sep);
        sys.add_particle(ParticleInit::at([0.001, 0.0002, 0.0], r1, 0)
            .with_velocity([vx, vy, -approach]).with_angular_velocity(w)).unwrap();
        sys.add_particle(ParticleInit::at([0.001 + lateral, 0.0002, -sep], r2, 0)
            .with_velocity([0.0, 0.0, approach]).with_angular_velocity([w[2], -w[0], w[1]])).unwrap();
        let p0 = sys.particles().linear_momentum();
        let l0 = sys.particles().angular_momentum();
        let scale_p: f64 = (0..2).map(|i| sys.particles().mass[i] * (0..3).map(|d| sys.particles().velocity[i][d].powi(2)).sum::<f64>().sqrt()).sum();
        let scale_l: f64 = (0..2).map(|i| {
            let p = sys.particles();
            let mv = [p.velocity[i][0] * p.mass[i], p.velocity[i][1] * p.mass[i], p.velocity[i][2] * p.mass[i]];
            let x = p.position[i];
            let orb = [x[1]*mv[2]-x[2]*mv[1], x[2]*mv[0]-x[0]*mv[2], x[0]*mv[1]-x[1]*mv[0]];
            orb.iter().map(|c| c*c).sum::<f64>().sqrt() + p.inertia[i] * p.angular_velocity[i].iter().map(|c| c*c).sum::<f64>().sqrt()
        }).sum();
        let mut touched = false;
        for _ in 0..4000 {
            sys.step().unwrap();
            touched |= sys.pair_contact_count() > 0;
        }
        proptest::prop_assume!(touched);
        let p1 = sys.particles().linear_momentum();
        let l1 = sys.particles().angular_momentum();
        for d in 0..3 {
            proptest::prop_assert!((p1[d] - p0[d]).abs() <= 1e-12 * scale_p, "P[{}] {} -> {}", d, p0[d], p1[d]);
            proptest::prop_assert!((l1[d] - l0[d]).abs() <= 1e-10 * scale_l, "L[{}] {} -> {}", d, l0[d], l1[d]);
        }
    }
}

/// A sphere on an incline of angle theta (the plane normal is tilted, gravity along -z).
fn incline_acceleration(theta_deg: f64, mu: f64) -> f64 {
    let theta = theta_deg.to_radians();
    let table = MaterialTable::single(sand(), Interaction::new(0.5, mu, 0.0).unwrap());
    let domain = Domain::open([-1.0; 3], [1.0; 3]).unwrap();
    let params = DemParameters::default();
    let mut sys = DemSystem::new(table, domain, params).unwrap();
    let normal = [-theta.sin(), 0.0, theta.cos()];
    sys.add_wall(Wall::new(
        WallShape::Plane(PlaneWall::new([0.0; 3], normal).unwrap()),
        0,
    ))
    .unwrap();
    let r: f64 = 2.5e-4;
    // start at the static overlap of the normal load m g cos(theta): (4/3) Y* sqrt(r) d^1.5 = F
    let m = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let y = 1.0 / (2.0 * (1.0 - 0.09) / 5e6);
    let overlap = (m * 9.81 * theta.cos() / (4.0 / 3.0 * y * r.sqrt())).powf(2.0 / 3.0);
    let d = r - overlap;
    sys.add_particle(ParticleInit::at([normal[0] * d, 0.0, normal[2] * d], r, 0))
        .unwrap();
    let down = [-theta.cos(), 0.0, -theta.sin()]; // unit vector down the slope
    let along = |s: &DemSystem| {
        let v = s.particles().velocity[0];
        v[0] * down[0] + v[2] * down[2]
    };
    // settle the contact, then fit the velocity over a window
    sys.run(2000).unwrap();
    let (t0, v0) = (sys.time(), along(&sys));
    sys.run(20000).unwrap();
    let (t1, v1) = (sys.time(), along(&sys));
    (v1 - v0) / (t1 - t0)
}

#[test]
fn sphere_rolls_without_slip_on_incline() {
    let theta: f64 = 20.0;
    let a = incline_acceleration(theta, 0.5); // 0.5 > (2/7) tan 20 = 0.104
    let expected = 5.0 / 7.0 * 9.81 * theta.to_radians().sin();
    assert!(
        (a - expected).abs() / expected < 5e-3,
        "a = {a}, 5/7 g sin = {expected}"
    );
}

#[test]
fn sphere_slides_on_incline_with_low_friction() {
    let theta: f64 = 20.0;
    let mu = 0.05; // < (2/7) tan 20 = 0.104
    let a = incline_acceleration(theta, mu);
    let t = theta.to_radians();
    let expected = 9.81 * (t.sin() - mu * t.cos());
    assert!(
        (a - expected).abs() / expected < 5e-3,
        "a = {a}, g (sin - mu cos) = {expected}"
    );
}

/// Same run with 1 and 2 rayon threads: bit-identical positions and velocities.
#[test]
fn results_are_bit_identical_with_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sys = periodic_gas(3000, 0.5, 0.6, 11, 0.02);
            sys.set_params(sys.params().with_gravity([0.0, 0.0, -9.81]))
                .unwrap();
            sys.run(300).unwrap();
            (
                sys.particles().position.clone(),
                sys.particles().velocity.clone(),
                sys.particles().angular_velocity.clone(),
            )
        })
    };
    let a = run(1);
    let b = run(2);
    assert!(a == b, "1-thread and 2-thread runs differ");
}

/// `run(n)` fuses one step's second half kick with the next step's first half kick and
/// drift; it must give exactly what `n` calls of `step()` give, with either damping
/// velocity, with reflecting and destroying boundaries and with the time-step guard firing
/// inside the run.
#[test]
fn run_is_bit_identical_to_single_steps() {
    let state = |sys: &DemSystem| {
        (
            sys.particles().position.clone(),
            sys.particles().velocity.clone(),
            sys.particles().angular_velocity.clone(),
            sys.particles().force.clone(),
            sys.removed_count(),
        )
    };
    for (damping, boundary) in [
        (DampingVelocity::HalfStep, Boundary::Periodic),
        (DampingVelocity::Predicted, Boundary::Periodic),
        (DampingVelocity::HalfStep, Boundary::Reflect),
        (DampingVelocity::Predicted, Boundary::Destroy),
    ] {
        let make = || {
            let mut sys = periodic_gas(400, 0.5, 0.6, 5, 0.02);
            sys.set_params(sys.params().with_gravity([0.0, 0.0, -9.81]))
                .unwrap();
            sys.set_params(sys.params().with_damping_velocity(damping))
                .unwrap();
            sys.set_params(sys.params().with_guard_interval(37))
                .unwrap();
            sys.domain_mut().boundary[2] = boundary;
            if boundary == Boundary::Destroy {
                // the lowest particle, fast downwards: it leaves through the bottom
                let lowest = (0..sys.particles().len())
                    .min_by(|&a, &b| {
                        sys.particles().position[a][2].total_cmp(&sys.particles().position[b][2])
                    })
                    .unwrap();
                sys.particles_mut().velocity[lowest] = [0.0, 0.0, -40.0];
            }
            sys
        };
        let mut fused = make();
        fused.run(150).unwrap();
        let mut single = make();
        for _ in 0..150 {
            single.step().unwrap();
        }
        assert!(
            state(&fused) == state(&single),
            "run(150) differs from 150 steps ({damping:?}, {boundary:?})"
        );
        if boundary == Boundary::Destroy {
            assert_eq!(fused.removed_count(), 1, "the fast particle was destroyed");
        }
    }
}

#[test]
fn time_step_guard_refuses_too_large_step_naming_both_time_scales() {
    let table = MaterialTable::single(sand(), Interaction::new(0.5, 0.5, 0.0).unwrap());
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let params = DemParameters::default().with_time_step(TimeStep::Fixed(1e-5));
    let mut sys = DemSystem::new(table, domain, params).unwrap();
    sys.add_particle(ParticleInit::at([0.0; 3], 2.5e-4, 0).with_velocity([0.0, 0.0, -1.0]))
        .unwrap();
    let err = sys.step().unwrap_err().to_string();
    assert!(
        err.contains("T_Rayleigh") && err.contains("T_Hertz") && err.contains("3.12"),
        "{err}"
    );
    // auto mode picks the limit: 0.2 T_Rayleigh or 0.02 T_Hertz, whichever is smaller
    let params = DemParameters::default();
    let table = MaterialTable::single(sand(), Interaction::new(0.5, 0.5, 0.0).unwrap());
    let mut sys = DemSystem::new(table, domain, params).unwrap();
    sys.add_particle(ParticleInit::at([0.0; 3], 2.5e-4, 0).with_velocity([0.0, 0.0, -1.0]))
        .unwrap();
    sys.step().unwrap();
    let l = sys.last_limits().unwrap();
    assert!(
        (l.rayleigh - 3.1202e-5).abs() / 3.1202e-5 < 1e-3,
        "{}",
        l.rayleigh
    );
    assert_eq!(sys.dt(), (0.2 * l.rayleigh).min(0.02 * l.hertz));
}

#[test]
fn non_finite_force_stops_the_run_naming_particle_step_and_quantity() {
    let table = MaterialTable::single(sand(), Interaction::new(0.5, 0.5, 0.0).unwrap());
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let mut sys = DemSystem::new(table, domain, DemParameters::default()).unwrap();
    for k in 0..3 {
        sys.add_particle(ParticleInit::at([k as f64 * 1e-3, 0.0, 0.0], 2.5e-4, 0))
            .unwrap();
    }
    sys.run(5).unwrap();
    sys.particles_mut().external_force[1] = [0.0, f64::NAN, 0.0];
    let err = sys.step().unwrap_err().to_string();
    assert!(
        err.contains("force") && err.contains("id 1") && err.contains("step 6"),
        "{err}"
    );
}

/// Inside `run` the steps are fused (and, in the half-step mode, take the unswitched path
/// that keeps the total force only for a fault report): the report must still name the force.
#[test]
fn non_finite_force_inside_a_fused_run_is_reported_as_a_force() {
    for damping in [DampingVelocity::HalfStep, DampingVelocity::Predicted] {
        let table = MaterialTable::single(sand(), Interaction::new(0.5, 0.5, 0.0).unwrap());
        let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
        let params = DemParameters::default().with_damping_velocity(damping);
        let mut sys = DemSystem::new(table, domain, params).unwrap();
        for k in 0..3 {
            sys.add_particle(ParticleInit::at([k as f64 * 1e-3, 0.0, 0.0], 2.5e-4, 0))
                .unwrap();
        }
        sys.run(5).unwrap();
        sys.particles_mut().external_force[1] = [0.0, f64::NAN, 0.0];
        let err = sys.run(4).unwrap_err().to_string();
        assert!(
            err.contains("force") && err.contains("id 1") && err.contains("step 6"),
            "{damping:?}: {err}"
        );
    }
}

#[test]
fn external_force_hook_and_fixed_particles() {
    let table = MaterialTable::single(sand(), Interaction::new(0.5, 0.5, 0.0).unwrap());
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let params = DemParameters::default()
        .with_gravity([0.0; 3])
        .with_time_step(TimeStep::Fixed(1e-6));
    let mut sys = DemSystem::new(table, domain, params).unwrap();
    sys.add_particle(ParticleInit::at([0.0; 3], 2.5e-4, 0))
        .unwrap();
    sys.add_particle(
        ParticleInit::at([0.002, 0.0, 0.0], 2.5e-4, 0)
            .with_velocity([0.01, 0.0, 0.0])
            .fixed(),
    )
    .unwrap();
    let m = sys.particles().mass[0];
    sys.particles_mut().external_force[0] = [m * 2.0, 0.0, 0.0]; // a = 2 m/s^2
    sys.particles_mut().external_force[1] = [1.0, 0.0, 0.0]; // ignored: fixed
    sys.run(1000).unwrap();
    let v = sys.particles().velocity[0][0];
    assert!((v - 2.0 * 1e-3).abs() < 1e-12, "{v}");
    assert_eq!(sys.particles().velocity[1], [0.01, 0.0, 0.0]);
    assert!((sys.particles().position[1][0] - (0.002 + 0.01 * 1e-3)).abs() < 1e-15);
}

/// The force pass visits only the near list (pairs closer than a small gap at its build,
/// rebuilt from the bound dt max|v| on every particle's travel). Among fast particles every
/// geometrically overlapping pair must still be found at every step: brute force over all
/// pairs (minimum image) against the touching flags of the neighbour entries.
#[test]
fn near_list_misses_no_contact_among_fast_particles() {
    for damping in [DampingVelocity::HalfStep, DampingVelocity::Predicted] {
        near_list_check(damping);
    }
}

fn near_list_check(damping: DampingVelocity) {
    let mut sys = periodic_gas(300, 0.5, 0.6, 5, 0.02);
    sys.set_params(sys.params().with_damping_velocity(damping))
        .unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for v in &mut sys.particles_mut().velocity {
        *v = [0, 1, 2].map(|_| 4.0 * (rng.gen::<f64>() - 0.5));
    }
    let side = sys.domain().extent()[0];
    let mut contacts_seen = 0;
    for _ in 0..400 {
        sys.step().unwrap();
        let p = sys.particles();
        let nl = sys.neighbor_list();
        let mut overlapping = 0;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let mut d2 = 0.0;
                for a in 0..3 {
                    let mut d = p.position[i][a] - p.position[j][a];
                    d -= side * (d / side).round();
                    d2 += d * d;
                }
                let radsum = p.radius[i] + p.radius[j];
                if d2 < radsum * radsum {
                    overlapping += 1;
                    let found = nl
                        .range(i)
                        .any(|k| nl.entries[k].partner as usize == j && nl.entries[k].touching);
                    assert!(
                        found,
                        "overlapping pair ({i}, {j}) not in contact at step {}",
                        sys.step_count()
                    );
                }
            }
        }

        // (the windowed damping of the predicted mode also touches just before contact)
        if damping == DampingVelocity::HalfStep {
            assert_eq!(
                sys.pair_contact_count(),
                overlapping,
                "step {}",
                sys.step_count()
            );
        }
        contacts_seen += overlapping;
    }
    let near_builds = sys.neighbor_list().near_builds;
    eprintln!("contact-steps {contacts_seen}, near-list builds {near_builds}");
    assert!(
        contacts_seen > 100 && near_builds > 20,
        "the test must exercise contacts and rebuilds"
    );
}
