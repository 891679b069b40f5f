//! Every scene in `examples/` runs through the one driver: it loads, builds into a
//! `Simulation` and takes steps, and the step's stages are timed whatever kind of scene it
//! is (particles only, fluid only, unresolved or resolved CFD-DEM).

use proppant::scene::{build, Scene};
use std::path::Path;

#[test]
fn every_example_builds_and_steps_through_the_driver() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        // sweep files (`proppant sweep`) are no scenes: tests/sweep_runs.rs loads them
        .filter(|p| !p.to_string_lossy().ends_with("_sweep.toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "examples: {files:?}");
    for file in &files {
        let scene = Scene::load(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let mut sim = build(&scene, file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let (t0, n0) = (sim.time(), sim.steps());
        sim.run_steps(3)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert!(sim.time() > t0 && sim.steps() > n0, "{}", file.display());
        let stages = sim.stage_times();
        assert!(!stages.is_empty(), "{}", file.display());
        assert!(
            stages
                .iter()
                .all(|s| s.seconds.is_finite() && s.seconds >= 0.0),
            "{}: {stages:?}",
            file.display()
        );
        assert!(
            stages.iter().any(|s| s.seconds > 0.0),
            "{}: no stage was timed: {stages:?}",
            file.display()
        );
        // the physics the scene names, and nothing else
        assert_eq!(sim.dem().is_some(), !scene.particles.is_empty());
        assert_eq!(sim.fluid().is_some(), scene.fluid.is_some());
    }
}
