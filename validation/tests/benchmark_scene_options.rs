//! The scene-language options the benchmarks of helper h1 added (each validated per section,
//! translated in `scene::build`), and the benchmark scene files: every one passes `check`.

use proppant::dem::DampingVelocity;
use proppant::scene::{self, Scene};
use std::path::Path;

const DROP: &str = r#"
gravity = [0.0, 0.0, 0.0]
[domain]
size = [0.02, 0.02, 0.02]
origin = [-0.01, -0.01, -0.01]
[[materials]]
name = "sphere"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.5
friction = 0.0
[[particles]]
material = "sphere"
diameter = 5e-4
placement = "explicit"
positions = [[0.0, 0.0, 3e-4]]
velocity = [0.0, 0.0, -0.1]
[time]
end = 1e-3
"#;

#[test]
fn hertz_fraction_is_validated_and_reaches_the_dem_guard() {
    let default = Scene::from_toml_str(DROP, "drop.toml").unwrap();
    let sim = scene::build(&default, Path::new("drop.toml")).unwrap();
    assert_eq!(
        sim.dem().unwrap().params().hertz_fraction(),
        proppant::dem::DemParameters::default().hertz_fraction()
    );
    let text = DROP.replace("end = 1e-3", "end = 1e-3\nhertz_fraction = 0.5");
    let half = Scene::from_toml_str(&text, "drop.toml").unwrap();
    let sim = scene::build(&half, Path::new("drop.toml")).unwrap();
    assert_eq!(sim.dem().unwrap().params().hertz_fraction(), 0.5);
    for bad in ["0.0", "1.5", "-0.1"] {
        let text = DROP.replace("end = 1e-3", &format!("end = 1e-3\nhertz_fraction = {bad}"));
        let e = Scene::from_toml_str(&text, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("time.hertz_fraction") && e.contains("(0, 1]"),
            "{e}"
        );
    }
}

#[test]
fn damping_velocity_is_named_in_the_dem_section() {
    let predicted = Scene::from_toml_str(DROP, "drop.toml").unwrap();
    let sim = scene::build(&predicted, Path::new("drop.toml")).unwrap();
    assert_eq!(
        sim.dem().unwrap().params().damping_velocity(),
        DampingVelocity::Predicted
    );
    let text = format!("{DROP}\n[dem]\ndamping_velocity = \"half-step\"\n");
    let half = Scene::from_toml_str(&text, "drop.toml").unwrap();
    let sim = scene::build(&half, Path::new("drop.toml")).unwrap();
    assert_eq!(
        sim.dem().unwrap().params().damping_velocity(),
        DampingVelocity::HalfStep
    );
    let text = format!("{DROP}\n[dem]\ndamping_velocity = \"full-step\"\n");
    let e = Scene::from_toml_str(&text, "drop.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("damping_velocity"), "{e}");
}

/// Every scene file of h1's benchmark folders parses, validates and passes `check`.
#[test]
fn benchmark_scene_files_pass_check() {
    let root = proppant_validation::repository_root().join("validation/benchmarks");
    let mut seen = 0;
    for folder in [
        "dem_contact",
        "fluid_verification",
        "fractal_profile",
        "fractal_surface",
    ] {
        let Ok(entries) = std::fs::read_dir(root.join(folder)) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|x| x == "toml") {
                let scene = Scene::load(&path).unwrap();
                scene::check(&scene, &path.display().to_string())
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                seen += 1;
            }
        }
    }
    assert!(seen >= 2, "found {seen} scene files");
}
