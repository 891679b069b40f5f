//! Every benchmark is a scene (issue 16): each one `vv --list` names has its folder
//! `validation/benchmarks/<name>/` with a README and scene files, and every scene file
//! there loads, passes what `proppant check` checks and builds into the driver
//! `proppant run` steps.

use proppant::scene::{build, check, Scene};
use proppant_validation::{benchmarks, repository_root};

/// Benchmarks with no scene of their own, and why (their README says so too).
const WITHOUT_SCENE: &[(&str, &str)] = &[(
    "fractal-profile",
    "the seed's Fig 4.14 checks the fractal estimators on 1-D Saupe profiles, and no scene \
     object is a 1-D profile (rows of a rough-fracture wall are a different process: Brown \
     surface rows read the PSD dimension 0.03-0.06 low); the 2-D wall is fractal-surface's scene",
)];

#[test]
fn every_benchmark_folder_has_a_readme_and_scenes_that_check_and_build() {
    let mut checked = 0;
    for bench in benchmarks::all() {
        let folder = repository_root()
            .join("validation")
            .join("benchmarks")
            .join(bench.name().replace('-', "_"));
        assert!(
            folder.join("README.md").is_file(),
            "{}: no README.md in {}",
            bench.name(),
            folder.display()
        );
        let mut scenes: Vec<_> = std::fs::read_dir(&folder)
            .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        scenes.sort();
        let exempt = WITHOUT_SCENE.iter().any(|(name, _)| *name == bench.name());
        assert!(
            exempt || !scenes.is_empty(),
            "{}: no scene file (*.toml) in {}",
            bench.name(),
            folder.display()
        );
        for file in &scenes {
            let name = file.display().to_string();
            let scene = Scene::load(file).unwrap_or_else(|e| panic!("{e}"));
            check(&scene, &name).unwrap_or_else(|e| panic!("proppant check {name}: {e}"));
            build(&scene, file).unwrap_or_else(|e| panic!("build {name}: {e}"));
            checked += 1;
        }
    }
    assert!(checked >= 8, "only {checked} benchmark scenes");
    for (name, _) in WITHOUT_SCENE {
        assert!(
            benchmarks::by_name(name).is_some(),
            "{name} is exempted but not a benchmark"
        );
    }
}
