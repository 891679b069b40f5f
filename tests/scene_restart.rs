//! Checkpoint and restart are bit-identical: 2N steps straight give the same state,
//! bit for bit, as N steps, a checkpoint, a restore and N more steps — with contacts
//! in progress (tangential histories), a periodic axis (wrapping at neighbour-list
//! rebuilds) and a moving wall. Both through the library and through `run_scene`.

use proppant::scene::{build, run_scene, RunOptions, Scene, Simulation};
use std::path::{Path, PathBuf};

const SCENE: &str = include_str!("fixtures/restart_two_materials.toml");

fn scene() -> Scene {
    Scene::from_toml_str(SCENE, "restart.toml").unwrap()
}

#[test]
fn n_plus_restart_plus_n_equals_two_n_bit_for_bit() {
    let s = scene();
    let file = Path::new("restart.toml");
    // N: 200 steps after the first particle-particle contact
    let mut first = build(&s, file).unwrap();
    while first.dem().unwrap().pair_contact_count() == 0 && first.steps() < 20_000 {
        first.step().unwrap();
    }
    first.run_steps(200).unwrap();
    let n = first.steps();
    let dem = first.dem().unwrap();
    assert!(
        dem.pair_contact_count() > 0,
        "the test must checkpoint during particle contacts"
    );
    let bytes = first.checkpoint().unwrap();
    drop(first);
    let mut resumed = Simulation::restore(&bytes, "memory").unwrap();
    assert_eq!(resumed.steps(), n);
    resumed.run_steps(n).unwrap();
    let mut straight = build(&s, file).unwrap();
    straight.run_steps(2 * n).unwrap();

    let a = straight.checkpoint().unwrap();
    let b = resumed.checkpoint().unwrap();
    assert_eq!(a.len(), b.len());
    assert!(a == b, "the restarted state differs from the straight run");
    let (pa, pb) = (
        &straight.dem().unwrap().particles(),
        &resumed.dem().unwrap().particles(),
    );
    for i in 0..pa.len() {
        for d in 0..3 {
            assert_eq!(pa.position[i][d].to_bits(), pb.position[i][d].to_bits());
            assert_eq!(
                pa.angular_velocity[i][d].to_bits(),
                pb.angular_velocity[i][d].to_bits()
            );
        }
    }
    // the particles moved across the periodic x faces and touched the moving wall's side
    assert!(straight.dem().unwrap().neighbor_list().builds > 1);
}

#[test]
fn a_damaged_checkpoint_is_an_error_not_a_panic() {
    let s = scene();
    let mut sim = build(&s, Path::new("restart.toml")).unwrap();
    sim.run_steps(50).unwrap();
    let bytes = sim.checkpoint().unwrap();
    for cut in [0, 10, bytes.len() / 2, bytes.len() - 1] {
        assert!(Simulation::restore(&bytes[..cut], "cut.bin").is_err());
    }
    let mut flipped = bytes.clone();
    let at = flipped.len() - 200;
    flipped[at] ^= 0xff; // an index or a float in the neighbour list: refused or finite state
    let _ = Simulation::restore(&flipped, "flipped.bin");
    // a different scene is refused
    let other = Scene::from_toml_str(
        &SCENE.replace("friction = 0.6", "friction = 0.5"),
        "other.toml",
    )
    .unwrap();
    let e = Simulation::restore_with(&bytes, "ck.bin", Some((&other, Path::new("other.toml"))))
        .unwrap_err();
    assert!(e.to_string().contains("differs"), "{e}");
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("proppant-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_run_command_restarts_bit_identically() {
    let dir = temp_dir("restart-cli");
    let scene_path = dir.join("scene.toml");
    let text = SCENE
        .replace("end = 0.02", "end = 6e-3")
        .replace("vtk = false", "vtk = true\ncheckpoint_every = 700");
    std::fs::write(&scene_path, &text).unwrap();
    let mut quiet = |_: &proppant::scene::Progress| {};
    let straight = dir.join("straight");
    let s = run_scene(
        &scene_path,
        &RunOptions {
            out: straight.clone(),
            restart: None,
        },
        &mut quiet,
    )
    .unwrap();
    let first = dir.join("first");
    run_scene(
        &scene_path,
        &RunOptions {
            out: first.clone(),
            restart: None,
        },
        &mut quiet,
    )
    .unwrap();
    // continue the second run from its first checkpoint, in the same directory
    let r = run_scene(
        &scene_path,
        &RunOptions {
            out: first.clone(),
            restart: Some(first.join("checkpoint_000000700.bin")),
        },
        &mut quiet,
    )
    .unwrap();
    assert_eq!(s.steps, r.steps);
    let a = std::fs::read(straight.join("checkpoint.bin")).unwrap();
    let b = std::fs::read(first.join("checkpoint.bin")).unwrap();
    assert!(a == b, "restarted run's final state differs");
    // the series after restart equals the straight one, row for row
    let sa = std::fs::read_to_string(straight.join("series.csv")).unwrap();
    let sb = std::fs::read_to_string(first.join("series.csv")).unwrap();
    assert_eq!(sa, sb);
    let pa = std::fs::read_to_string(straight.join("particles.pvd")).unwrap();
    let pb = std::fs::read_to_string(first.join("particles.pvd")).unwrap();
    assert_eq!(pa, pb);
    let _ = std::fs::remove_dir_all(dir);
}

/// Run `examples/<name>` for `n` steps, checkpoint, restore and run `n` more; also run
/// it `2n` steps straight. Returns (straight, resumed, the checkpoint bytes).
fn straight_and_resumed(name: &str, n: u64) -> (Simulation, Simulation, Vec<u8>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    let s = Scene::load(&path).unwrap();
    let mut first = build(&s, &path).unwrap();
    first.run_steps(n).unwrap();
    let bytes = first.checkpoint().unwrap();
    drop(first);
    let mut resumed = Simulation::restore(&bytes, "memory").unwrap();
    resumed.run_steps(n).unwrap();
    let mut straight = build(&s, &path).unwrap();
    straight.run_steps(2 * n).unwrap();
    (straight, resumed, bytes)
}

#[test]
fn fluid_only_restart_is_bit_identical() {
    let (straight, resumed, _) = straight_and_resumed("rough_fracture_channel.toml", 4);
    assert!(
        straight.dem().is_none(),
        "no particles: no DEM system, no neighbour lists"
    );
    assert_eq!(straight.report().fluid_cells, 16000);
    let f = straight.fluid().unwrap();
    assert!(f.kinetic_energy() > 0.0, "the forcing set the fluid moving");
    assert!(straight.checkpoint().unwrap() == resumed.checkpoint().unwrap());
}

#[test]
fn coupled_unresolved_restart_is_bit_identical() {
    let n = 30; // coupled steps of 100 DEM steps each
    let (straight, resumed, _) = straight_and_resumed("settling_unresolved.toml", n);
    assert_eq!(straight.steps(), 100 * 2 * n);
    let v = straight.dem().unwrap().particles().velocity[0][2];
    assert!(v < 0.0, "the particle settles");
    assert!(straight.checkpoint().unwrap() == resumed.checkpoint().unwrap());
}

#[test]
fn coupled_resolved_restart_is_bit_identical() {
    let n = 4; // coupled steps of 10 DEM steps each
    let (straight, resumed, bytes) = straight_and_resumed("slot_conveyance_resolved.toml", n);
    assert_eq!(straight.steps(), 10 * 2 * n);
    let v = straight.dem().unwrap().particles().velocity[0][0];
    assert!(v > 0.0, "the flow accelerates the particle: vx = {v}");
    assert!(straight.checkpoint().unwrap() == resumed.checkpoint().unwrap());
    // the recorded previous motions matter: forgetting them changes the continuation
    let mut forgetful = Simulation::restore(&bytes, "memory").unwrap();
    forgetful.ib_mut().unwrap().reset_history();
    forgetful.run_steps(n).unwrap();
    assert!(
        straight.checkpoint().unwrap() != forgetful.checkpoint().unwrap(),
        "the test would not notice a lost IB history"
    );
}
