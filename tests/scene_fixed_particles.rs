//! `[[particles]] fixed = true`: immobile particles in a scene. A grain dropped onto a fixed
//! grain rebounds off it while the fixed one stays exactly where it was placed, and a fixed
//! group with a velocity is refused with the field named.

use proppant::scene::{build, Scene};
use std::path::Path;

/// A 0.5 mm grain dropped from 1.5 mm above a fixed grain of the same size, no walls.
const STACK: &str = include_str!("fixtures/grain_on_fixed_grain.toml");

#[test]
fn a_fixed_grain_stays_put_and_the_dropped_grain_rebounds_off_it() {
    let scene = Scene::from_toml_str(STACK, "stack.toml").unwrap();
    let mut sim = build(&scene, Path::new("stack.toml")).unwrap();
    let start = sim.dem().unwrap().particles().position[0];
    let mut lowest_gap = f64::INFINITY;
    let mut rebounded = false;
    let mut previous_vz = 0.0;
    while sim.time() < 0.03 {
        sim.step().unwrap();
        let p = sim.dem().unwrap().particles();
        let gap = p.position[1][2] - p.position[0][2] - 5e-4;
        lowest_gap = lowest_gap.min(gap);
        let vz = p.velocity[1][2];
        rebounded |= previous_vz < 0.0 && vz > 0.0 && gap < 1e-5;
        previous_vz = vz;
        assert_eq!(p.position[0], start, "the fixed grain moved");
        assert_eq!(p.velocity[0], [0.0; 3], "the fixed grain has a velocity");
    }
    assert!(
        rebounded,
        "the dropped grain never rebounded off the fixed one"
    );
    // overlap of soft (E = 5e6 Pa) grains at ~0.17 m/s: a few per cent of the radius at most
    assert!(
        lowest_gap > -0.05 * 2.5e-4 && lowest_gap < 0.0,
        "largest overlap {}",
        -lowest_gap
    );
}

#[test]
fn a_fixed_group_keeps_its_flag_in_run_toml_and_refuses_a_velocity() {
    let scene = Scene::from_toml_str(STACK, "stack.toml").unwrap();
    let again = Scene::from_toml_str(&scene.to_toml().unwrap(), "run.toml").unwrap();
    assert!(again.particles[0].fixed && !again.particles[1].fixed);
    let moving = STACK.replacen(
        "fixed = true",
        "fixed = true\nvelocity = [0.0, 0.0, -0.1]",
        1,
    );
    let e = Scene::from_toml_str(&moving, "stack.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("particles[0].velocity") && e.contains("fixed"),
        "{e}"
    );
}
