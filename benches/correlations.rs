//! criterion benchmarks of the closed forms and the analysis kernels: terminal settling
//! (Brent solve per call), mean nearest-neighbour distance and contact counting (cell list,
//! throughput in particles per second).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use proppant::analysis::{count_contacts, mean_nearest_neighbour_distance};
use proppant::correlations::{terminal_settling, SettlingSphere, SingleSphereDrag};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn settling(c: &mut Criterion) {
    let mut group = c.benchmark_group("terminal-settling");
    let sphere = SettlingSphere::new(0.5e-3, 2600.0, 1000.0, 0.003);
    for law in SingleSphereDrag::ALL {
        group.bench_function(law.name(), |b| {
            b.iter(|| terminal_settling(black_box(&sphere), law).unwrap())
        });
    }
    group.finish();
}

fn slurry(n: usize) -> (Vec<[f64; 3]>, Vec<f64>) {
    // Particles of d = 0.5 mm at ~10 % volume fraction in a 1 mm wide slot.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let volume = n as f64 * std::f64::consts::PI / 6.0 * 0.5e-3f64.powi(3) / 0.1;
    let side = (volume / 1e-3).sqrt();
    let p = (0..n)
        .map(|_| {
            [
                rng.gen::<f64>() * side,
                rng.gen::<f64>() * 1e-3,
                rng.gen::<f64>() * side,
            ]
        })
        .collect();
    (p, vec![0.25e-3; n])
}

fn neighbours(c: &mut Criterion) {
    let mut group = c.benchmark_group("particle-statistics");
    for &n in &[1_000usize, 20_000] {
        let (positions, radii) = slurry(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("mean-nearest-neighbour", n), &n, |b, _| {
            b.iter(|| mean_nearest_neighbour_distance(black_box(&positions)).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("count-contacts", n), &n, |b, _| {
            b.iter(|| count_contacts(black_box(&positions), &radii, 1e-6).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, settling, neighbours);
criterion_main!(benches);
