//! Criterion benches of the unresolved-coupling kernels: void fraction and force
//! distribution for 10k and 100k particles per scheme (0.5 mm spheres at 20 %
//! solids, cells of 3.33 d, periodic). The coupled step is benched in
//! `validation/benches/coupled.rs` (it runs the sludge-line set-up).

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
criterion_group!(benches, kernels);
criterion_main!(benches);
