//! The DEM time-step guard's contact-damping bound (`TimeStepLimits::damping`): a grain
//! held by several strongly damped contacts is braked at a rate the binary-impact Hertz
//! limit does not see; the auto step keeps under the scheme's stability interval over that
//! rate, a fixed step above it is recorded, not refused (the bound is conservative).

use proppant::dem::contact::ContactLaw;
use proppant::dem::*;

/// A grain at the centre of a cross of six fixed neighbours, each overlapping it by
/// `overlap` (no gravity, at rest), restitution `e`, friction 0.6.
fn cross(e: f64, overlap: f64, params: DemParameters) -> DemSystem {
    let material = Material::new(2600.0, 5e6, 0.3).unwrap();
    let table = MaterialTable::single(material, Interaction::new(e, 0.6, 0.0).unwrap());
    let domain = Domain::open([-2e-3; 3], [2e-3; 3]).unwrap();
    let mut dem = DemSystem::new(table, domain, params.with_gravity([0.0; 3])).unwrap();
    let r = 2.5e-4;
    dem.add_particle(ParticleInit::at([0.0; 3], r, 0)).unwrap();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut x = [0.0; 3];
            x[axis] = sign * (2.0 * r - overlap);
            let mut p = ParticleInit::at(x, r, 0);
            p.fixed = true;
            dem.add_particle(p).unwrap();
        }
    }
    dem.rebuild_neighbors().unwrap();
    dem
}

#[test]
fn the_damping_bound_is_the_gershgorin_rate_of_the_contacts_and_sets_the_auto_step() {
    let overlap = 2e-6;
    let mut dem = cross(0.051, overlap, DemParameters::default());
    let limits = dem.time_step_limits();
    // the centre grain's six contacts with fixed partners: m* = m, R* = r/2
    let p = dem.particles();
    let (m, r, inertia) = (p.mass[0], p.radius[0], p.inertia[0]);
    let pair = *dem.materials().pair(0, 0);
    let (_, gamma_n, _, gamma_t) =
        ContactModel::HertzMindlin.stiffness_and_damping(&pair, overlap, r / 2.0, m);
    let translational = 6.0 * (2.0 * gamma_n + 4.0 * gamma_t) / m;
    let rotational = 6.0 * 4.0 * gamma_t * r * r / inertia;
    let rate = translational.max(rotational);
    // the predicted damping velocity's interval is 1
    let expected = 1.0 / rate;
    assert!(
        (limits.damping - expected).abs() <= 1e-9 * expected,
        "{:e} vs {expected:e}",
        limits.damping
    );
    // heavily damped and six contacts: below the Hertz and Rayleigh limits, so it sets
    // the auto step, and the refused limit max_dt stays the Rayleigh/Hertz one
    assert!(limits.damping < limits.max_dt, "{limits:?}");
    assert_eq!(limits.auto_dt(), limits.damping);
    dem.check_time_step().unwrap();
    assert_eq!(dem.dt(), limits.damping);

    // the half-step scheme's interval is 2
    let half = cross(
        0.051,
        overlap,
        DemParameters::default().with_damping_velocity(DampingVelocity::HalfStep),
    );
    let h = half.time_step_limits().damping;
    assert!((h - 2.0 * expected).abs() <= 1e-9 * expected, "{h:e}");

    // without contacts there is no bound
    let apart = cross(0.051, -1e-5, DemParameters::default());
    assert_eq!(apart.time_step_limits().damping, f64::INFINITY);
}

#[test]
fn a_fixed_step_above_the_damping_bound_runs_and_is_recorded() {
    let overlap = 2e-6;
    let probe = cross(0.051, overlap, DemParameters::default());
    let bound = probe.time_step_limits().damping;
    let hard = probe.time_step_limits().max_dt;
    assert!(bound < hard);
    let dt = 0.5 * (bound + hard);
    let mut dem = cross(
        0.051,
        overlap,
        DemParameters::default().with_time_step(TimeStep::Fixed(dt)),
    );
    // the guard checks every guard_interval (100) steps
    dem.run(150)
        .expect("a step within the Rayleigh/Hertz limit is not refused");
    let (count, worst) = dem.damping_exceedances();
    assert!(count >= 1, "recorded {count} times");
    assert!(worst > 1.0, "worst {worst}");
}

#[test]
fn a_wall_contact_counts_with_the_walls_motion_prescribed() {
    let material = Material::new(2600.0, 5e6, 0.3).unwrap();
    let table = MaterialTable::single(material, Interaction::new(0.051, 0.6, 0.0).unwrap());
    let domain = Domain::open([-2e-3; 3], [2e-3; 3]).unwrap();
    let params = DemParameters::default().with_gravity([0.0; 3]);
    let mut dem = DemSystem::new(table, domain, params).unwrap();
    let (r, overlap) = (2.5e-4, 2e-6);
    dem.add_particle(ParticleInit::at([0.0, 0.0, r - overlap], r, 0))
        .unwrap();
    let plane = PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap();
    dem.add_wall(Wall::new(WallShape::Plane(plane), 0)).unwrap();
    dem.rebuild_neighbors().unwrap();
    let p = dem.particles();
    let (m, inertia) = (p.mass[0], p.inertia[0]);
    let pair = *dem.materials().pair(0, 0);
    let (_, gamma_n, _, gamma_t) =
        ContactModel::HertzMindlin.stiffness_and_damping(&pair, overlap, r, m);
    let rate = ((gamma_n + 2.0 * gamma_t) / m).max(2.0 * gamma_t * r * r / inertia);
    let bound = dem.time_step_limits().damping;
    assert!(
        (bound - 1.0 / rate).abs() <= 1e-9 / rate,
        "{bound:e} vs {:e}",
        1.0 / rate
    );
}
