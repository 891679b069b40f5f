//! Criterion benches of the unresolved-coupling kernels: void fraction and force
//! distribution for 10k and 100k particles per scheme (0.5 mm spheres at 20 %
//! solids, cells of 3.33 d, periodic), and one coupled step (when the cores allow).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use proppant::coupling::unresolved::{CouplingDomain, ParticleStencils, VoidFractionScheme};
use proppant::fluid::Grid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `count` particles of radius 0.25 mm at 20 % solids in a periodic cube with cells of 3.33 d.
fn scene(count: usize) -> (CouplingDomain, Vec<[f64; 3]>, Vec<f64>) {
    let r = 2.5e-4;
    let volume = count as f64 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r / 0.2;
    let h = 3.33 * 2.0 * r;
    let n = (volume.cbrt() / h).ceil() as usize;
    let grid = Grid::new(n, n, n, h, [0.0; 3]).unwrap();
    let side = n as f64 * h;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let pos = (0..count)
        .map(|_| {
            [
                rng.gen::<f64>() * side,
                rng.gen::<f64>() * side,
                rng.gen::<f64>() * side,
            ]
        })
        .collect();
    (CouplingDomain::new(grid, [true; 3]), pos, vec![r; count])
}

fn kernels(c: &mut Criterion) {
    let mut group = c.benchmark_group("unresolved");
    group.sample_size(10);
    for count in [10_000usize, 100_000] {
        let (domain, pos, radii) = scene(count);
        let n = domain.grid.cells();
        group.throughput(Throughput::Elements(count as u64));
        for scheme in [
            VoidFractionScheme::Centre,
            VoidFractionScheme::Divided,
            VoidFractionScheme::smoothed(),
        ] {
            let mut st = ParticleStencils::new();
            let mut alpha = vec![1.0; n];
            group.bench_with_input(
                BenchmarkId::new(format!("void_fraction/{}", scheme.label()), count),
                &count,
                |b, _| {
                    b.iter(|| {
                        st.build(&domain, &scheme, &pos, &radii).unwrap();
                        st.void_fraction(&domain.grid, &radii, &mut alpha);
                    })
                },
            );
            let forces = vec![[1e-7, -2e-7, 3e-7]; count];
            let mut source = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            group.bench_with_input(
                BenchmarkId::new(format!("distribute/{}", scheme.label()), count),
                &count,
                |b, _| b.iter(|| st.distribute(&domain.grid, &forces, -1.0, &mut source)),
            );
        }
    }
    group.finish();
}

/// One coupled step (fluid solve + void fraction + forces + DEM sub-steps) of the quick
/// sludge-line suspension at C = 30 % (954 particles, 3 x 3 x 5 cells, 4 DEM steps per
/// CFD step); prints the cost per particle and DEM step.
fn coupled_step(c: &mut Criterion) {
    use proppant::coupling::unresolved::CouplingModel;
    use proppant::validation::benchmarks::sludge_line::{build, SludgeControls};
    let controls = SludgeControls::quick();
    let mut group = c.benchmark_group("unresolved-coupled");
    group.sample_size(10);
    for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
        let (mut sim, _) = build(0.3, model, controls).unwrap();
        for _ in 0..20 {
            sim.step().unwrap(); // past the start-up
        }
        let n = sim.dem.particles().len();
        let steps = controls.dem_steps_per_cfd_step;
        group.throughput(Throughput::Elements((n * steps) as u64));
        group.bench_function(BenchmarkId::new("step", model.label()), |b| {
            b.iter(|| sim.step().unwrap())
        });
        let t = std::time::Instant::now();
        let reps = 50;
        for _ in 0..reps {
            sim.step().unwrap();
        }
        let per = t.elapsed().as_secs_f64() / reps as f64;
        eprintln!(
            "coupled step {}: {:.3} ms for {n} particles x {steps} DEM steps = {:.0} ns per particle-step (stages so far: {:?})",
            model.label(),
            1e3 * per,
            1e9 * per / (n * steps) as f64,
            sim.coupling.times
        );
    }
    group.finish();
}

criterion_group!(benches, kernels, coupled_step);
criterion_main!(benches);
