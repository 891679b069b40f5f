//! DEM benchmarks.
//!
//! `cargo bench --bench dem` runs the criterion benchmarks: the contact-force loop and the
//! neighbour-list build at N = 5 000 and 50 000, reported as particle-steps per second.
//! `cargo bench --bench dem -- lattice NX NY NZ V0 NSTEPS [half-step|predicted]` runs the
//! LIGGGHTS side-by-side scene of benches/peers/liggghts_dem.sh (the same scene as
//! /work/shared/peers/liggghts/in.dem_lattice) and prints its timing and final energies.

use criterion::{Criterion, Throughput};
use proppant::dem::*;
use std::time::Instant;

/// Spheres d = 0.5 mm on a simple-cubic lattice a = 0.6 mm in a closed box of 6 plane walls,
/// rho 2600, E 5e6, nu 0.3, e 0.5, mu 0.6, Hertz with history, gravity, dt = 1e-6 s,
/// skin 0.25 mm, with LIGGGHTS' deterministic jitter velocity (in.dem_lattice header).
fn lattice_scene(nx: usize, ny: usize, nz: usize, v0: f64, damping: DampingVelocity) -> DemSystem {
    let a = 0.0006;
    let d = 0.0005;
    let hi = [nx as f64 * a, ny as f64 * a, nz as f64 * a];
    let material = Material::new(2600.0, 5e6, 0.3).unwrap();
    let table = MaterialTable::single(material, Interaction::new(0.5, 0.6, 0.0).unwrap());
    let domain = Domain::open([0.0; 3], hi).unwrap();
    let params = DemParameters::default()
        .with_gravity([0.0, 0.0, -9.81])
        .with_time_step(TimeStep::Fixed(1e-6))
        .with_skin(Some(0.00025))
        .with_damping_velocity(damping);
    let mut sys = DemSystem::new(table, domain, params).unwrap();
    for axis in 0..3 {
        for (point, sign) in [(0.0, 1.0), (hi[axis], -1.0)] {
            let mut p = [0.0; 3];
            let mut n = [0.0; 3];
            p[axis] = point;
            n[axis] = sign;
            sys.add_wall(Wall::new(
                WallShape::Plane(PlaneWall::new(p, n).unwrap()),
                0,
            ))
            .unwrap();
        }
    }
    // LIGGGHTS create_atoms loops x fastest within y within z
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let x = [
                    (i as f64 + 0.5) * a,
                    (j as f64 + 0.5) * a,
                    (k as f64 + 0.5) * a,
                ];
                let (xs, ys, zs) = (x[0] / a, x[1] / a, x[2] / a);
                let v = [
                    v0 * (12.9898 * xs + 78.233 * ys + 37.719 * zs).sin(),
                    v0 * (39.346 * xs + 11.135 * ys + 83.155 * zs).sin(),
                    v0 * (73.156 * xs + 52.235 * ys + 9.151 * zs).sin(),
                ];
                sys.add_particle(ParticleInit::at(x, d / 2.0, 0).with_velocity(v))
                    .unwrap();
            }
        }
    }
    sys
}

fn lattice_main(args: &[String]) {
    let num = |k: usize, default: f64| -> f64 {
        args.get(k).and_then(|s| s.parse().ok()).unwrap_or(default)
    };
    let (nx, ny, nz) = (
        num(0, 25.0) as usize,
        num(1, 20.0) as usize,
        num(2, 10.0) as usize,
    );
    let v0 = num(3, 0.05);
    let steps = num(4, 20000.0) as u64;
    let damping = match args.get(5).map(|s| s.as_str()) {
        Some("predicted") => DampingVelocity::Predicted,
        _ => DampingVelocity::HalfStep,
    };
    let mut sys = lattice_scene(nx, ny, nz, v0, damping);
    let n = sys.particles().len();
    sys.step().unwrap(); // set-up (guard, first neighbour build, first forces)
    let start = Instant::now();
    sys.run(steps - 1).unwrap();
    let wall = start.elapsed().as_secs_f64();
    let t = sys.timers();
    println!(
        "PROPPANT N={n} steps={steps} threads={} wall_s={wall:.4} ns_per_particle_step={:.2}",
        rayon::current_num_threads(),
        1e9 * wall / (n as f64 * (steps - 1) as f64)
    );
    println!(
        "STAGES integrate={:.3} neighbor={:.3} pairs={:.3} walls={:.3} builds={} near_builds={} \
         entries={} near_entries={}",
        t.integrate,
        t.neighbor,
        t.pair_forces,
        t.wall_forces,
        sys.neighbor_list().builds,
        sys.neighbor_list().near_builds,
        sys.neighbor_list().len(),
        sys.neighbor_list().near.len()
    );
    println!(
        "FINAL KE_trans = {:.6e} J, KE_rot = {:.6e} J, pair contacts = {}",
        sys.particles().kinetic_energy_translational(),
        sys.particles().kinetic_energy_rotational(),
        sys.pair_contact_count()
    );
}

fn criterion_benches(c: &mut Criterion) {
    for (nx, ny, nz) in [(25, 20, 10), (50, 40, 25)] {
        let n = nx * ny * nz;
        let mut group = c.benchmark_group(format!("dem N={n}"));
        group.throughput(Throughput::Elements(n as u64));
        group.sample_size(10);
        let mut sys = lattice_scene(nx, ny, nz, 0.05, DampingVelocity::HalfStep);
        sys.run(2000).unwrap(); // a settling state with contacts
        group.bench_function(
            "step (contacts + walls + integration), particle-steps/s",
            |b| b.iter(|| sys.step().unwrap()),
        );
        group.bench_function("contact-force pass, particle-steps/s", |b| {
            b.iter(|| sys.recompute_forces().unwrap())
        });
        group.bench_function("neighbour-list build, particles/s", |b| {
            b.iter(|| sys.rebuild_neighbors().unwrap())
        });
        group.finish();
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    if args.first().map(|s| s.as_str()) == Some("lattice") {
        lattice_main(&args[1..]);
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    criterion_benches(&mut c);
    c.final_summary();
}
