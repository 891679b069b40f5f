//! A run killed with SIGKILL and restarted from its newest checkpoint ends in the same state,
//! bit for bit, as an uninterrupted run; every checkpoint the killed run left is whole (they
//! are written to a temporary file and renamed into place), and a truncated one is refused
//! with a message, not a panic.

use proppant::scene::Simulation;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The two-material restart scene run longer, with a checkpoint every 2000 steps.
fn scene_text() -> String {
    include_str!("fixtures/restart_two_materials.toml")
        .replacen("end = 0.02", "end = 0.12", 1)
        .replacen("every = 1000", "every = 1000\ncheckpoint_every = 2000", 1)
}

fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("proppant-kill-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.toml"), scene_text()).unwrap();
    dir
}

fn proppant(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_proppant"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// The checkpoints `checkpoint_<step>.bin` in `out`, by step.
fn step_checkpoints(out: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(out)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    let name = p.file_name().unwrap().to_string_lossy().into_owned();
                    name.starts_with("checkpoint_") && name.ends_with(".bin")
                })
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

#[test]
fn a_killed_run_restarted_from_its_newest_checkpoint_ends_bit_identical() {
    let dir = workdir("run");
    // the uninterrupted run
    let straight = proppant(&dir, &["run", "scene.toml", "--out", "straight"]);
    assert!(straight.status.success(), "{straight:?}");
    // the same run, killed once it has written a few checkpoints
    let mut child = Command::new(env!("CARGO_BIN_EXE_proppant"))
        .args(["run", "scene.toml", "--out", "killed"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while step_checkpoints(&dir.join("killed")).len() < 3 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed"
        );
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let left = step_checkpoints(&dir.join("killed"));
    assert!(
        !dir.join("killed/checkpoint.bin").exists(),
        "the killed run reached its end"
    );
    // every checkpoint the killed run left opens whole
    for file in &left {
        let bytes = std::fs::read(file).unwrap();
        Simulation::restore(&bytes, &file.display().to_string())
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    }
    let newest = left.last().unwrap().strip_prefix(&dir).unwrap().to_owned();
    let newest = newest.to_string_lossy();
    let resumed = proppant(
        &dir,
        &["run", "scene.toml", "--out", "killed", "--restart", &newest],
    );
    assert!(resumed.status.success(), "{resumed:?}");
    let a = std::fs::read(dir.join("straight/checkpoint.bin")).unwrap();
    let b = std::fs::read(dir.join("killed/checkpoint.bin")).unwrap();
    assert!(a == b, "the restarted run's final state differs");
    let series_a = std::fs::read_to_string(dir.join("straight/series.csv")).unwrap();
    let series_b = std::fs::read_to_string(dir.join("killed/series.csv")).unwrap();
    assert_eq!(series_a, series_b, "series.csv differs after the restart");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_truncated_checkpoint_is_refused_with_a_message() {
    let dir = workdir("truncated");
    let run = proppant(&dir, &["run", "scene.toml", "--out", "a"]);
    assert!(run.status.success(), "{run:?}");
    let bytes = std::fs::read(dir.join("a/checkpoint_000002000.bin")).unwrap();
    for (name, damaged) in [
        ("half.bin", bytes[..bytes.len() / 2].to_vec()),
        ("last-byte-cut.bin", bytes[..bytes.len() - 1].to_vec()),
    ] {
        std::fs::write(dir.join(name), damaged).unwrap();
        let out = proppant(
            &dir,
            &["run", "scene.toml", "--out", "b", "--restart", name],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {stderr}");
        assert!(
            stderr.contains(name) && (stderr.contains("checksum") || stderr.contains("truncated")),
            "{name}: {stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
