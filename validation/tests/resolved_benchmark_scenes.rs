//! The resolved benchmarks' scene files (`ib-drag-verification`, `wall-settling`,
//! `wake-drag`): each passes `proppant check`, and each file is the base case its
//! benchmark varies (run as written through the scene driver, it gives the benchmark's
//! value of that case).

use proppant::scene::Scene;
use proppant_validation::benchmarks::ib_drag_verification::run_array;
use proppant_validation::setups::resolved_scene::{self, SteadyStop};

const FOLDERS: [&str; 3] = ["ib_drag_verification", "wall_settling", "wake_drag"];

#[test]
fn every_resolved_benchmark_scene_passes_proppant_check() {
    let mut seen = 0;
    for folder in FOLDERS {
        let dir = resolved_scene::scene_path(folder, "");
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
                proppant::scene::check(&scene, &path.display().to_string())
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                proppant::scene::build(&scene, &path)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                seen += 1;
            }
        }
        assert!(dir.join("README.md").exists(), "{folder} has no README.md");
    }
    assert!(seen >= 3, "only {seen} scene files found");
}

#[test]
fn the_array_scene_file_is_the_base_case_of_the_benchmark() {
    // array.toml as written (c = 0.125, 10 cells/d, box and centre rounded to 4 digits)
    // against the benchmark's exact c = 0.125 case.
    let (scene, path) = resolved_scene::load("ib_drag_verification", "array.toml").unwrap();
    let mut sim = proppant::scene::build(&scene, &path).unwrap();
    let run = resolved_scene::run_to_steady(
        &mut sim,
        SteadyStop {
            window: 50,
            tolerance: 2e-5,
            min_steps: 200,
            max_steps: 40_000,
        },
    )
    .unwrap();
    assert!(run.converged);
    let stokes = 6.0 * std::f64::consts::PI * 1.0 * 0.5e-3 * 1e-3;
    let k_file = run.forces[0][0] / stokes;
    let k_benchmark = run_array(0.125, 10.0, 40_000).unwrap().k;
    assert!(
        (k_file / k_benchmark - 1.0).abs() < 2e-3,
        "file {k_file} benchmark {k_benchmark}"
    );
}

#[test]
fn a_sphere_thicker_than_its_half_gap_mesh_builds() {
    // wall-settling at d/a = 0.9 meshes a half gap thinner than the sphere (the sphere on
    // the mid-plane slip face): explicit centres inside the domain are enough.
    let (mut scene, path) = resolved_scene::load("wall_settling", "stokes.toml").unwrap();
    scene.domain.size[1] = 2.5e-4;
    scene.particles[0].positions[0][1] = 2.5e-4;
    let sim = resolved_scene::build_varied(&scene, &path).unwrap();
    assert_eq!(sim.dem().unwrap().particles().len(), 1);
    // a centre outside the domain is still refused
    scene.particles[0].positions[0][1] = 3.0e-4;
    assert!(resolved_scene::build_varied(&scene, &path).is_err());
}
