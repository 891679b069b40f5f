//! A coupled scene with `dem_dt = "auto"` runs: the driver re-fixes the DEM step before
//! each CFD step at the guard's limit with headroom for the speeds to grow
//! (`DemSystem::refit_time_step_for_coupling`), so the `interval` DEM steps of one CFD step
//! share one step and the guard inside it accepts it. Before, the step fixed at the start
//! was refused at the guard's first check once contacts between the randomly placed grains
//! of the sludge-line scene sped them up. A restart continues bit-identically.

use proppant::scene::{build, Scene};
use proppant::simulation::Simulation;
use std::path::Path;

fn sludge_scene_with_auto_step() -> (Scene, std::path::PathBuf) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/benchmarks/sludge_line/scene.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let auto = text.replacen("dem_dt = 2e-6", "dem_dt = \"auto\"", 1);
    assert_ne!(
        auto, text,
        "the scene names its DEM step as the test expects"
    );
    (
        Scene::from_toml_str(&auto, "sludge_auto.toml").unwrap(),
        path,
    )
}

#[test]
fn an_auto_dem_step_holds_through_each_cfd_step_and_restarts_bit_identically() {
    let (scene, path) = sludge_scene_with_auto_step();
    let mut sim = build(&scene, &path).unwrap();
    let interval = 10; // the scene's coupling.interval
    let mut steps = Vec::new();
    for _ in 0..40 {
        let (t0, n0, dt) = (sim.time(), sim.steps(), sim.dt());
        sim.step()
            .expect("the guard accepts the re-fixed auto step through the CFD step");
        assert_eq!(sim.steps() - n0, interval);
        // the CFD step is `interval` DEM steps of one size
        assert!(
            ((sim.time() - t0) - dt).abs() <= 1e-12 * dt,
            "{} vs {dt}",
            sim.time() - t0
        );
        let dem_dt = sim.dem().unwrap().dt();
        let limit = sim.dem().unwrap().time_step_limits().max_dt;
        assert!(dem_dt <= limit, "{dem_dt:e} above the guard's {limit:e}");
        steps.push(dem_dt);
    }
    assert!(
        sim.steps() > 100,
        "past the guard's first check inside the run"
    );
    assert!(steps.iter().all(|dt| dt.is_finite() && *dt > 0.0));

    // restart half-way: the continuation is bit-identical
    let mut first = build(&scene, &path).unwrap();
    first.run_steps(20).unwrap();
    let bytes = first.checkpoint().unwrap();
    let mut resumed = Simulation::restore(&bytes, "memory").unwrap();
    resumed.run_steps(20).unwrap();
    assert!(sim.checkpoint().unwrap() == resumed.checkpoint().unwrap());
}

/// The sludge-line suspension packed densely at random (`placement = "random-dense"`, the
/// realisation of seed 1964): inside a CFD step a collision speeds a grain past the refit's
/// headroom, and the guard finds the auto step up to 1.116 x its limit. The run goes on (the
/// overshoot is recorded and the next CFD step re-fixed); a step more than
/// `COUPLED_OVERSHOOT_LIMIT` x the limit still stops it, naming the field.
#[test]
fn a_coupled_auto_step_overshoot_inside_a_cfd_step_is_recorded_and_a_large_one_refused() {
    use proppant::dem::COUPLED_OVERSHOOT_LIMIT;
    let (scene, path) = sludge_scene_with_auto_step();
    let mut scene = scene;
    let group = &mut scene.particles[0];
    group.placement = proppant::scene::schema::Placement::RandomDense;
    group.seed = 1964;
    let mut sim = build(&scene, &path).unwrap();
    sim.run_steps(7497)
        .expect("the run goes on past small overshoots");
    let (count, worst) = sim.dem().unwrap().guard_overshoots();
    assert!(count > 0, "this realisation exercises the overshoot");
    assert!(
        worst > 1.0 && worst <= COUPLED_OVERSHOOT_LIMIT,
        "{count} overshoots, worst {worst}"
    );

    // a grain 100 x faster than anything before: the step is far above the limit
    let mut sim = build(&scene, &path).unwrap();
    sim.step().unwrap();
    {
        let dem = sim.dem_mut().unwrap();
        dem.particles_mut().velocity[0] = [0.0, 0.0, -5.0];
        let err = dem.check_time_step().unwrap_err().to_string();
        assert!(
            err.contains("dem.time_step (auto, fixed for this CFD step)"),
            "{err}"
        );
    }
}
