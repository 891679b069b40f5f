//! The unresolved coupling's drag exchange (`coupling.drag_exchange`): the explicit
//! exchange refuses a CFD step longer than its exchange time 1 / (beta/m_p +
//! K/(rho_f alpha_f)), naming both response times; the semi-implicit exchange (the fluid
//! takes -K u at the new velocity, CFDEM's implicit Ksl; the particles beta (u_s - v) at
//! every DEM step) runs the dense suspension at several particle response times and keeps
//! it bounded, and gives the single settling particle the explicit exchange's terminal
//! velocity.

use proppant::scene::schema::{Coupling, DragExchangeName, Placement, TimeStep};
use proppant::scene::{build, Scene};
use std::path::{Path, PathBuf};

fn scene_file(relative: &str) -> (Scene, PathBuf) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    let text = std::fs::read_to_string(&path).unwrap();
    (Scene::from_toml_str(&text, relative).unwrap(), path)
}

fn set_exchange(scene: &mut Scene, exchange: DragExchangeName, interval: Option<usize>) {
    match &mut scene.coupling {
        Coupling::Unresolved {
            drag_exchange,
            interval: i,
            ..
        } => {
            *drag_exchange = exchange;
            if let Some(n) = interval {
                *i = n;
            }
        }
        other => panic!("not an unresolved scene: {other:?}"),
    }
}

/// The sludge-line suspension (0.5 mm grains, 2600 kg/m^3, mu = 3 mPa s, x_cfd = 3.33 d)
/// packed at C = 50 % with the scene's DEM step of 2e-6 s and `interval` DEM steps per CFD
/// step.
fn dense_suspension(exchange: DragExchangeName, interval: usize) -> (Scene, PathBuf) {
    let (mut scene, path) = scene_file("validation/benchmarks/sludge_line/scene.toml");
    assert_eq!(scene.time.dem_dt, TimeStep::Fixed(2e-6), "the scene's step");
    let group = &mut scene.particles[0];
    group.placement = Placement::RandomDense;
    group.volume_fraction = Some(0.5);
    set_exchange(&mut scene, exchange, Some(interval));
    (scene, path)
}

#[test]
fn the_explicit_exchange_refuses_a_step_above_its_exchange_time_and_the_semi_implicit_runs_it() {
    // the seed's CFD step (10 x 2e-6 s) is within the explicit exchange time, measured
    // 3.18e-4 s here (particle response time 1.35e-3 s, fluid response time 4.16e-4 s)
    let (scene, path) = dense_suspension(DragExchangeName::Explicit, 10);
    let explicit = build(&scene, &path).expect("2e-5 s is within the exchange time");
    let exchange_time = explicit.unresolved().unwrap().exchange_time();
    assert!(
        exchange_time > 2e-4 && exchange_time < 4e-4,
        "exchange time {exchange_time:e} s"
    );
    drop(explicit);

    // 4e-4 s (200 x 2e-6 s) is above it: refused, naming both response times
    let (scene, path) = dense_suspension(DragExchangeName::Explicit, 200);
    let err = match build(&scene, &path) {
        Ok(_) => panic!("the explicit exchange took 4e-4 s above its exchange time"),
        Err(e) => e.to_string(),
    };
    for words in [
        "coupling CFD step (time.dem_dt x coupling.interval) = 4.0000e-4 s",
        "explicit drag exchange time",
        "particle response time",
        "fluid response time",
        "semi-implicit",
    ] {
        assert!(err.contains(words), "{words:?} missing from: {err}");
    }

    // the semi-implicit exchange at 4e-3 s (2000 x 2e-6 s: 12 x the explicit exchange
    // time, 3 x the particle response time, within the fluid's CFL bound of ~7e-3 s): 5 CFD
    // steps, bounded
    let (scene, path) = dense_suspension(DragExchangeName::SemiImplicit, 2000);
    let mut sim = match build(&scene, &path) {
        Ok(sim) => sim,
        Err(e) => panic!("the semi-implicit exchange refused 4e-3 s: {e}"),
    };
    let particle_time = sim.unresolved().unwrap().exchange_time();
    assert!(particle_time < 2e-3, "{particle_time:e} s");
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let dem = sim.dem().unwrap();
    let v = &dem.particles().velocity;
    let mean_w = v.iter().map(|u| u[2]).sum::<f64>() / v.len() as f64;
    let fastest = v
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .fold(0.0, f64::max);
    // the suspension's mean velocity stays below one grain's terminal speed (~0.0375
    // m/s) and no grain runs away
    assert!(mean_w.abs() < 0.0375, "mean w {mean_w}");
    assert!(fastest.is_finite() && fastest < 0.1, "fastest {fastest}");
    let fluid = sim.fluid().unwrap();
    for c in 0..fluid.grid().cells() {
        let u = fluid.cell_velocity(c);
        assert!(u.iter().all(|x| x.is_finite() && x.abs() < 0.1), "{u:?}");
    }
}

#[test]
fn the_semi_implicit_exchange_gives_the_single_particle_the_explicit_terminal_velocity() {
    let speed = |exchange: DragExchangeName| -> f64 {
        let (mut scene, path) = scene_file("validation/benchmarks/terminal_velocity/scene.toml");
        set_exchange(&mut scene, exchange, None);
        let mut sim = build(&scene, &path).unwrap();
        while sim.time() < 0.1 {
            sim.step().unwrap();
        }
        -sim.dem().unwrap().particles().velocity[0][2]
    };
    let explicit = speed(DragExchangeName::Explicit);
    let semi_implicit = speed(DragExchangeName::SemiImplicit);
    assert!(explicit > 0.03, "settling at {explicit} m/s");
    // the two exchanges differ by dt K (u^(n+1) - u^n), which vanishes at terminal speed
    assert!(
        (semi_implicit - explicit).abs() < 2e-3 * explicit,
        "semi-implicit {semi_implicit} vs explicit {explicit}"
    );
}
