//! DEM walls (mesh / height field against the analytic plane, moving walls), boundaries
//! (periodic, reflect, destroy), insertion regions and the stiff / extreme cases.

use proppant::dem::*;

fn sand() -> Material {
    Material::new(2600.0, 5e6, 0.3).unwrap()
}

fn system(material: Material, gravity: [f64; 3], domain: Domain) -> DemSystem {
    let table = MaterialTable::single(material, Interaction::new(0.5, 0.6, 0.0).unwrap());
    let params = DemParameters::default().with_gravity(gravity);
    DemSystem::new(table, domain, params).unwrap()
}

/// A sphere rolling (and sliding) across a flat plane of many triangles feels the same
/// force as on the analytic plane at every step, to 1e-9 relative.
#[test]
fn sphere_on_triangulated_plane_feels_the_analytic_plane_force() {
    let r = 2.5e-4;
    let n = 40;
    let h = 1e-4; // triangles smaller than the sphere: many edges and vertices crossed
    let heights = vec![0.0; (n + 1) * (n + 1)];
    let hf = WallHeightMap::new(n + 1, n + 1, [h, h], [-0.5 * n as f64 * h; 2], heights).unwrap();
    let mesh = WallMesh::new(&hf.triangles()).unwrap();
    let shapes = [
        WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap()),
        WallShape::Mesh(mesh),
        WallShape::HeightMap(hf),
    ];
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let mut systems: Vec<DemSystem> = shapes
        .into_iter()
        .map(|shape| {
            let mut s = system(sand(), [0.0, 0.0, -9.81], domain);
            s.add_wall(Wall::new(shape, 0)).unwrap();
            s.add_particle(
                ParticleInit::at([-1.2e-3, -0.7e-3, 0.999 * r], r, 0)
                    .with_velocity([0.25, 0.13, -0.01])
                    .with_angular_velocity([0.0, 300.0, 0.0]),
            )
            .unwrap();
            s
        })
        .collect();
    let mut steps_in_contact = 0;
    for _ in 0..3000 {
        for s in systems.iter_mut() {
            s.step().unwrap();
        }
        let f0 = systems[0].particles().force[0];
        let t0 = systems[0].particles().torque[0];
        let scale = f0.iter().map(|c| c * c).sum::<f64>().sqrt();
        let tscale = t0.iter().map(|c| c * c).sum::<f64>().sqrt().max(1e-30);
        if systems[0].particles().position[0][2] < r {
            steps_in_contact += 1;
        }
        for s in &systems[1..] {
            for d in 0..3 {
                let df = (s.particles().force[0][d] - f0[d]).abs();
                assert!(
                    df <= 1e-9 * scale,
                    "force {:?} vs plane {:?}",
                    s.particles().force[0],
                    f0
                );
                let dt = (s.particles().torque[0][d] - t0[d]).abs();
                assert!(
                    dt <= 1e-9 * tscale.max(1e-9 * scale * r),
                    "torque {:?} vs {:?}",
                    s.particles().torque[0],
                    t0
                );
            }
        }
    }
    assert!(
        steps_in_contact > 1000,
        "the sphere must roll on the surface ({steps_in_contact})"
    );
    // it crossed many triangles
    let x = systems[1].particles().position[0];
    assert!(x[0] > -1.2e-3 + 10.0 * h, "{x:?}");
}

/// A sphere resting in a V-shaped valley of a height field: two face contacts, force balance.
#[test]
fn sphere_in_height_field_valley_is_held_by_two_faces() {
    let r = 2.5e-4;
    let nx = 21;
    let dx = 1e-4;
    let mut heights = Vec::new();
    for _j in 0..nx {
        for i in 0..nx {
            let x = (i as f64 - 10.0) * dx;
            heights.push(x.abs()); // 45 degree valley along y
        }
    }
    let hf = WallHeightMap::new(nx, nx, [dx, dx], [-10.0 * dx; 2], heights).unwrap();
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let mut s = system(sand(), [0.0, 0.0, -9.81], domain);
    s.add_wall(Wall::new(WallShape::HeightMap(hf), 0)).unwrap();
    // touching both faces: centre at height r sqrt(2) above the valley line
    s.add_particle(ParticleInit::at([0.0, 0.0, r * 2f64.sqrt()], r, 0))
        .unwrap();
    s.run(20000).unwrap();
    let p = s.particles();
    let m = p.mass[0];
    assert!(
        p.position[0][0].abs() < 1e-9,
        "stays centred: {:?}",
        p.position[0]
    );
    let v: f64 = p.velocity[0].iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(v < 1e-5, "at rest: {v}");
    // the two faces carry the weight: total force ~ 0
    assert!(p.force[0][2].abs() < 1e-3 * m * 9.81, "{:?}", p.force[0]);
}

#[test]
fn moving_wall_pushes_a_particle() {
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let mut s = system(sand(), [0.0; 3], domain);
    let r = 2.5e-4;
    s.add_wall(
        Wall::new(
            WallShape::Plane(PlaneWall::new([0.0; 3], [1.0, 0.0, 0.0]).unwrap()),
            0,
        )
        .moving([0.05, 0.0, 0.0]),
    )
    .unwrap();
    s.add_particle(ParticleInit::at([2.0 * r, 0.0, 0.0], r, 0))
        .unwrap();
    s.run(4000).unwrap();
    let v = s.particles().velocity[0][0];
    // elastic-ish rebound from a wall moving at 0.05 m/s: v = (1 + e) 0.05 with e = 0.5
    assert!((v - 0.075).abs() / 0.075 < 1e-3, "{v}");
    assert!((s.walls()[0].displacement[0] - 0.05 * s.time()).abs() < 1e-12);
}

#[test]
fn periodic_boundary_wraps_and_interacts_across() {
    let l = 0.003;
    let domain = Domain::new([0.0; 3], [l; 3], [Boundary::Periodic; 3]).unwrap();
    let mut s = system(sand(), [0.0; 3], domain);
    let r = 2.5e-4;
    // two spheres approaching each other across the x boundary
    s.add_particle(
        ParticleInit::at([0.1 * r + r, 0.0015, 0.0015], r, 0).with_velocity([-0.1, 0.0, 0.0]),
    )
    .unwrap();
    s.add_particle(
        ParticleInit::at([l - 1.2 * r, 0.0015, 0.0015], r, 0).with_velocity([0.1, 0.0, 0.0]),
    )
    .unwrap();
    s.run(3000).unwrap();
    // they collided through the boundary and separated with e = 0.5
    let v0 = s.particles().velocity[0][0];
    let v1 = s.particles().velocity[1][0];
    assert!(
        (v0 - 0.05).abs() < 1e-3 && (v1 + 0.05).abs() < 1e-3,
        "{v0} {v1}"
    );
    for x in &s.particles().position {
        assert!(x[0] >= -0.5 * r && x[0] <= l + 0.5 * r);
    }
}

#[test]
fn reflect_and_destroy_boundaries() {
    let l = 0.004;
    let domain = Domain::new(
        [0.0; 3],
        [l; 3],
        [Boundary::Reflect, Boundary::Destroy, Boundary::Open],
    )
    .unwrap();
    let mut s = system(sand(), [0.0; 3], domain);
    let r = 2.5e-4;
    let kept = s
        .add_particle(ParticleInit::at([0.001, 0.002, 0.002], r, 0).with_velocity([-0.5, 0.0, 0.0]))
        .unwrap();
    let gone = s
        .add_particle(ParticleInit::at([0.003, 0.003, 0.003], r, 0).with_velocity([0.0, 0.5, 0.0]))
        .unwrap();
    s.run(5000).unwrap();
    assert_eq!(s.removed_count(), 1);
    assert_eq!(s.particles().len(), 1);
    assert_eq!(s.particles().id, vec![kept]);
    assert!(s.particles().index_of(gone).is_none());
    assert!(s.particles().velocity[0][0] > 0.0, "reflected");
    assert!(s.particles().position[0][0] >= 0.0);
    assert_eq!(s.particles().external_force.len(), 1);
}

#[test]
fn factory_inserts_without_overlap_up_to_target_fraction() {
    let domain = Domain::open([0.0; 3], [0.004; 3]).unwrap();
    let mut s = system(sand(), [0.0, 0.0, -9.81], domain);
    s.add_wall(Wall::new(
        WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap()),
        0,
    ))
    .unwrap();
    let f = Factory::new(
        [0.0, 0.0, 0.002],
        [0.004, 0.004, 0.004],
        [2.0e-4, 2.5e-4],
        0,
        [0.0; 3],
        0.1,
        1e6,
        42,
    );
    s.add_factory(f).unwrap();
    s.run(200).unwrap();
    let fraction = s.factories()[0].volume_fraction(s.particles());
    assert!(s.factories()[0].inserted > 20);
    // inserted up to the target (particles fall out of the region meanwhile)
    assert!(fraction <= 0.1 + 0.02, "{fraction}");
    let p = s.particles();
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d: f64 = (0..3)
                .map(|a| (p.position[i][a] - p.position[j][a]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(d > 0.95 * (p.radius[i] + p.radius[j]), "overlap {i} {j}");
        }
    }
    // bad factory input is refused by name
    let bad = Factory::new(
        [0.0; 3],
        [0.001; 3],
        [2.0e-4, 2.5e-4],
        0,
        [0.0; 3],
        0.9,
        1.0,
        1,
    );
    let e = s.add_factory(bad).unwrap_err().to_string();
    assert!(e.contains("target_volume_fraction"), "{e}");
}

/// Glass (E = 7e10 Pa) and a very dense particle (rho = 2e5): stable with the automatic
/// step, a particle created touching a wall, two slightly overlapping particles; a large
/// initial overlap is refused with a message naming both particles.
#[test]
fn stiff_and_extreme_cases_are_stable_or_refused() {
    for (density, youngs) in [(2500.0, 7e10), (2e5, 5e6), (2e5, 7e10)] {
        let m = Material::new(density, youngs, 0.25).unwrap();
        let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
        let mut s = system(m, [0.0, 0.0, -9.81], domain);
        s.add_wall(Wall::new(
            WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap()),
            0,
        ))
        .unwrap();
        let r = 2.5e-4;
        s.add_particle(ParticleInit::at([0.0, 0.0, r], r, 0))
            .unwrap(); // touching the wall
        s.add_particle(ParticleInit::at([0.0, 0.0, 3.0 * r - 0.01 * r], r, 0))
            .unwrap(); // overlap 1 % of r
        s.add_particle(ParticleInit::at([0.002, 0.0, 0.003], r, 0).with_velocity([0.0, 0.0, -2.0]))
            .unwrap();
        s.set_params(s.params().with_impact_speed(4.0)).unwrap();
        s.step().unwrap();
        let e0 = s.kinetic_energy()
            + s.elastic_energy()
            + 9.81
                * (0..3)
                    .map(|i| s.particles().mass[i] * s.particles().position[i][2])
                    .sum::<f64>();
        s.run(20000).unwrap();
        let p = s.particles();
        let e1 = s.kinetic_energy()
            + s.elastic_energy()
            + 9.81 * (0..3).map(|i| p.mass[i] * p.position[i][2]).sum::<f64>();
        assert!(
            e1 <= e0 * (1.0 + 1e-6) + 1e-15,
            "energy grew: {e0} -> {e1} (rho {density}, E {youngs})"
        );
        for x in &p.position {
            assert!(x.iter().all(|c| c.is_finite()) && x[2] > 0.0, "{x:?}");
        }
    }
    // a large overlap is refused with a clear message
    let domain = Domain::open([-0.01; 3], [0.01; 3]).unwrap();
    let mut s = system(sand(), [0.0; 3], domain);
    s.add_particle(ParticleInit::at([0.0; 3], 2.5e-4, 0))
        .unwrap();
    s.add_particle(ParticleInit::at([3e-4, 0.0, 0.0], 2.5e-4, 0))
        .unwrap();
    let e = s.step().unwrap_err().to_string();
    assert!(
        e.contains("overlap") && e.contains("id 0") && e.contains("id 1"),
        "{e}"
    );
}
