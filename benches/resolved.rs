//! IB forcing and force integration per particle at 10 cells per diameter:
//! coverage (exact overlap on the four MAC point families), rigid-velocity
//! imposition with momentum exchange, and the eq 3.33 pressure-force sum.
//! Reports time per particle-step; divide by the covered points for ns per cell.
//!
//! `resolved_step_64_particles_128cubed`: one full resolved step (fluid step, coverage of
//! 64 moving spheres, interpolated forcing, projection, forces, Newton update) of 64
//! free spheres at 10 cells per diameter on a 128^3 triply periodic grid (2.1 million
//! cells); ns per cell-step = the step time / 128^3 (printed).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use proppant::coupling::resolved::{
    impose_rigid_velocity, pressure_force, step_free_spheres, FreeSphere, FreeSphereBuffers,
    IbCoupling, MacLayouts, ParticleCoverage, RigidMotion,
};
use proppant::fluid::{
    Boundaries, FluidSolver, Grid, MeanVelocityForcing, Numerics, ViscousScheme,
};
use std::time::Duration;

fn ib_per_particle(c: &mut Criterion) {
    let h = 5e-5;
    let d = 10.0 * h;
    let grid = Grid::new(32, 32, 32, h, [0.0; 3]).unwrap();
    let layouts = MacLayouts::new(&grid, [false; 3]);
    let mut u: Vec<Vec<f64>> = (0..3).map(|a| vec![0.01; layouts.faces[a].len()]).collect();
    let p: Vec<f64> = (0..grid.cells()).map(|i| (i % 7) as f64).collect();
    let mut cov = ParticleCoverage::default();
    let motion = RigidMotion {
        velocity: [0.0, 0.0, -0.02],
        angular_velocity: [1.0, 0.0, 2.0],
    };
    let mut step = 0u64;
    cov.compute(&layouts, [8e-4, 8e-4, 8e-4], 0.5 * d);
    let covered: usize = cov.faces.iter().map(|f| f.points.len()).sum();
    eprintln!("covered face points per particle at d/h = 10: {covered}");
    c.bench_function("ib_coverage_force_per_particle_d10", |b| {
        b.iter(|| {
            step += 1;
            // A moving particle: the coverage is recomputed every step.
            let shift = 1e-7 * (step % 100) as f64;
            cov.compute_faces(&layouts, [8e-4 + shift, 8e-4, 8e-4 - shift], 0.5 * d);
            let [a, bb, cc] = &mut u[..] else {
                unreachable!()
            };
            let ex = impose_rigid_velocity(&cov, &motion, [a, bb, cc], 1000.0, h);
            let fp = pressure_force(&cov, &layouts, &p);
            black_box((ex, fp))
        })
    });
    c.bench_function("ib_forcing_only_per_particle_d10", |b| {
        b.iter(|| {
            let [a, bb, cc] = &mut u[..] else {
                unreachable!()
            };
            let ex = impose_rigid_velocity(&cov, &motion, [a, bb, cc], 1000.0, h);
            black_box(ex)
        })
    });
}

fn resolved_step_64_particles(c: &mut Criterion) {
    let n = 128;
    let h = 5e-5;
    let d = 10.0 * h;
    let grid = Grid::new(n, n, n, h, [0.0; 3]).unwrap();
    let mut fluid = FluidSolver::new(grid, Boundaries::triply_periodic(), 1000.0, 0.003).unwrap();
    fluid
        .set_numerics(Numerics {
            viscous_scheme: ViscousScheme::Explicit,
            check_direct_solve: false,
            ..*fluid.numerics()
        })
        .unwrap();
    fluid
        .set_mean_velocity_forcing(Some(MeanVelocityForcing {
            axis: 2,
            target: 0.0,
        }))
        .unwrap();
    let mut ib = IbCoupling::new(&fluid);
    ib.gravity = [0.0, 0.0, -9.81];
    // 4 x 4 x 4 lattice, spacing 32 cells (3.2 d), solid fraction 1.6 %, settling at ~v_t.
    let mut spheres: Vec<FreeSphere> = (0..64)
        .map(|i| {
            let ijk = [i % 4, (i / 4) % 4, i / 16];
            FreeSphere {
                position: std::array::from_fn(|a| (32.0 * ijk[a] as f64 + 16.3) * h),
                velocity: [0.0, 0.0, -0.04],
                angular_velocity: [0.0; 3],
                radius: 0.5 * d,
                density: 2600.0,
            }
        })
        .collect();
    let mut buffers = FreeSphereBuffers::default();
    let dt = 0.95 * h * h * 1000.0 / (16.0 * 0.003);
    // Warm the coupling (coverage buffers, pressure solver plans).
    step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt).unwrap();
    let cells = (n * n * n) as f64;
    let mut group = c.benchmark_group("resolved_step");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("resolved_step_64_particles_128cubed", |b| {
        b.iter(|| {
            step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt).unwrap();
        })
    });
    group.finish();
    let start = std::time::Instant::now();
    let steps = 3;
    for _ in 0..steps {
        step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt).unwrap();
    }
    let per_step = start.elapsed().as_secs_f64() / steps as f64;
    eprintln!(
        "resolved step, 64 particles, 128^3 cells: {:.3} s per step = {:.0} ns per cell-step \
         (IB work included)",
        per_step,
        per_step * 1e9 / cells
    );
}

criterion_group!(benches, ib_per_particle, resolved_step_64_particles);
criterion_main!(benches);
