//! Criterion bench of one coupled step of the unresolved CFD-DEM (Model A and B) on the
//! sludge-line benchmark's quick scene (C = 30 %), with the per-stage times.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

/// One coupled step (fluid solve + void fraction + forces + DEM sub-steps) of the quick
/// sludge-line suspension at C = 30 % (954 particles, 3 x 3 x 5 cells, the quick tier's DEM
/// steps per CFD step), built through `proppant::scene::build`; prints the cost per particle and DEM step.
fn coupled_step(c: &mut Criterion) {
    use proppant::scene::schema::CouplingModel;
    use proppant_validation::benchmarks::sludge_line::{sludge_scene, SludgeControls, SCENE_FILE};
    use proppant_validation::setups::unresolved_scene as scene;
    let controls = SludgeControls::quick();
    let mut group = c.benchmark_group("unresolved-coupled");
    group.sample_size(10);
    for (model, label) in [(CouplingModel::A, "model-a"), (CouplingModel::B, "model-b")] {
        let s = sludge_scene(0.3, model, controls).unwrap();
        let mut sim = scene::build(&s, SCENE_FILE).unwrap();
        for _ in 0..20 {
            sim.step().unwrap(); // past the start-up
        }
        let n = scene::dem(&sim).unwrap().particles().len();
        let steps = controls.dem_steps_per_cfd_step;
        group.throughput(Throughput::Elements((n * steps) as u64));
        group.bench_function(BenchmarkId::new("step", label), |b| {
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
            label,
            1e3 * per,
            1e9 * per / (n * steps) as f64,
            scene::coupling(&sim).unwrap().times
        );
    }
    group.finish();
}

criterion_group!(benches, coupled_step);
criterion_main!(benches);
