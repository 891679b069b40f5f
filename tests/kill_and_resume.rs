//! Runs that survive faults: `proppant run` killed with SIGKILL at many random instants —
//! while it steps and while it writes a checkpoint — and restarted each time from its newest
//! checkpoint, ends in the same state, bit for bit, as an uninterrupted run.
//!
//! After every kill each checkpoint file in the output directory is either absent or
//! byte-identical to the uninterrupted run's file of the same step (never part of one: they
//! are written to `<name>.tmp`, fsync'd and renamed into place); a kill that found a `.tmp`
//! file landed inside a checkpoint write, and the test requires at least one such kill.
//! At the end the final checkpoint, every step checkpoint and `series.csv` equal the
//! uninterrupted run's, and no temporary file is left.

use proppant::scene::Simulation;
use proppant::sweep::layout::newest_checkpoint;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// About 2000 particles falling onto a plane (some in contact at the end), about 2000 DEM
/// steps with a 1 MB checkpoint every 50: writing a checkpoint (its fsync) takes about as
/// long as the 50 steps, so random kills land in both.
const SCENE: &str = r#"
name = "kill and resume"
gravity = [0.0, 0.0, -9.81]
[domain]
size = [5e-3, 5e-3, 5e-3]
particle_boundary = ["periodic", "periodic", "reflect"]
[[materials]]
name = "sand"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.5
friction = 0.5
[[particles]]
material = "sand"
diameter_range = [2e-4, 2.5e-4]
placement = "lattice"
volume_fraction = 0.2
region = { min = [0.0, 0.0, 0.0], max = [5e-3, 5e-3, 2.5e-3] }
velocity = [0.02, 0.0, -0.1]
seed = 3
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "sand"
[time]
end = 1.4e-3
[output]
every = 50
vtk = false
checkpoint_every = 50
"#;

/// Kills after which the run is let finish (more while none has landed in a write).
const KILLS: usize = 12;
/// The most kills in all.
const MAX_KILLS: usize = 40;

fn workdir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("proppant-kill-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.toml"), SCENE).unwrap();
    dir
}

/// `proppant run scene.toml --out OUT [--restart CK]`, output discarded.
fn spawn(dir: &Path, out: &str, restart: Option<&Path>) -> Child {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_proppant"));
    cmd.args(["run", "scene.toml", "--out", out]);
    if let Some(ck) = restart {
        cmd.arg("--restart").arg(ck);
    }
    cmd.current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// File names in `dir` that end with `suffix`, sorted.
fn files(dir: &Path, suffix: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(suffix))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// The step of `checkpoint_<step>.bin` (None for the final `checkpoint.bin`).
fn step_of(path: &Path) -> Option<u64> {
    path.file_name()?
        .to_str()?
        .strip_prefix("checkpoint_")?
        .strip_suffix(".bin")?
        .parse()
        .ok()
}

/// Every checkpoint in `killed` is byte-identical to the straight run's file of that name.
fn assert_whole(killed: &Path, straight: &Path, after: &str) {
    for name in files(killed, ".bin") {
        let a = std::fs::read(killed.join(&name)).unwrap();
        let b = std::fs::read(straight.join(&name)).unwrap_or_else(|e| {
            panic!("{after}: {name} has no counterpart in the straight run: {e}")
        });
        assert!(
            a == b,
            "{after}: {name} differs from the straight run's ({} bytes against {}): {}",
            a.len(),
            b.len(),
            Simulation::restore(&a, &name)
                .err()
                .map_or("it opens".into(), |e| e.to_string())
        );
    }
}

/// A small deterministic generator for the kill instants (xorshift64*).
struct Random(u64);
impl Random {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_run_killed_at_random_instants_and_resumed_ends_bit_identical() {
    let dir = workdir();
    let straight = dir.join("straight");
    let killed = dir.join("killed");
    // the uninterrupted run, timed: the kills are spread over its checkpoint interval
    let started = Instant::now();
    let out = spawn(&dir, "straight", None).wait_with_output().unwrap();
    assert!(out.status.success(), "{out:?}");
    let wall = started.elapsed().as_secs_f64();
    let written = files(&straight, ".bin").len();
    assert!(written > 30, "{written} checkpoints");
    let interval = wall / written as f64;

    let mut random = Random(0x9e37_79b9_7f4a_7c15);
    let (mut kills, mut in_write, mut restarts) = (0usize, 0usize, 0usize);
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let from = newest_checkpoint(&killed);
        let from_step = from.as_deref().and_then(step_of).unwrap_or(0);
        if from.as_deref().is_some_and(|p| step_of(p).is_none()) {
            break; // checkpoint.bin: the run reached its end before the last kill
        }
        let mut child = spawn(&dir, "killed", from.as_deref());
        restarts += from.is_some() as usize;
        if kills >= MAX_KILLS || (kills >= KILLS && in_write > 0) {
            let out = child.wait_with_output().unwrap();
            assert!(out.status.success(), "the last restart failed: {out:?}");
            break;
        }
        // wait for progress (a checkpoint newer than the one restarted from), then kill at
        // a random instant within the next two checkpoint intervals
        let mut finished = false;
        loop {
            if child.try_wait().unwrap().is_some() {
                finished = true;
                break;
            }
            let newest = newest_checkpoint(&killed);
            if newest
                .as_deref()
                .is_some_and(|p| step_of(p).is_none_or(|s| s > from_step))
            {
                break;
            }
            assert!(Instant::now() < deadline, "no progress after {kills} kills");
            std::thread::sleep(Duration::from_millis(1));
        }
        if finished {
            let out = child.wait_with_output().unwrap();
            assert!(out.status.success(), "{out:?}");
            break;
        }
        std::thread::sleep(Duration::from_secs_f64(2.0 * interval * random.unit()));
        if child.try_wait().unwrap().is_some() {
            let out = child.wait_with_output().unwrap();
            assert!(out.status.success(), "{out:?}");
            break;
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        kills += 1;
        in_write += !files(&killed, ".tmp").is_empty() as usize;
        assert_whole(&killed, &straight, &format!("kill {kills}"));
    }
    eprintln!(
        "{kills} kills ({in_write} inside a checkpoint write), {restarts} restarts; straight run {wall:.2} s, {written} checkpoints"
    );
    assert!(kills >= KILLS, "the run ended after only {kills} kills");
    assert!(
        in_write > 0,
        "none of {kills} kills landed inside a checkpoint write"
    );
    assert!(
        killed.join("checkpoint.bin").is_file(),
        "the resumed run did not finish"
    );
    assert_whole(&killed, &straight, "the end");
    assert_eq!(
        files(&killed, ".bin"),
        files(&straight, ".bin"),
        "the resumed run's checkpoints"
    );
    assert!(files(&killed, ".tmp").is_empty(), "temporary files left");
    let series = |d: &Path| std::fs::read_to_string(d.join("series.csv")).unwrap();
    assert_eq!(series(&killed), series(&straight), "series.csv differs");
    let _ = std::fs::remove_dir_all(&dir);
}
