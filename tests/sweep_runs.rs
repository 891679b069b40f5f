//! `proppant sweep` running cases: a killed sweep started again skips its finished cases and
//! restarts the unfinished one from its checkpoint, ending with the same `cases.csv` as an
//! uninterrupted sweep; the Slurm script's array tasks run locally give that table too; a
//! failed case is recorded with its error and does not stop the others.

use proppant::sweep::{collect, local, Manifest, Sweep};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// Three drops of examples/rebound_drop.toml (0.3 s simulated, a checkpoint every 10000
/// steps), varying the restitution.
fn sweep_text(end: f64) -> String {
    format!(
        r#"
name = "drops"
base = "{}"
[set]
"time.end" = {end}
"output.vtk" = false
"output.checkpoint_every" = 10000
[[parameters]]
name = "e"
path = "materials[0].restitution"
values = [0.5, 0.7, 0.9]
"#,
        example("rebound_drop.toml").display()
    )
}

fn workdir(name: &str, end: f64) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("proppant-sweeprun-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("sweep.toml"), sweep_text(end)).unwrap();
    dir
}

fn proppant(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_proppant"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// `cases.csv` as one map per row, without the columns that differ between two runs of the
/// same case (the wall time, and where a resumed run restarted from).
fn table(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.unwrap().iter().map(String::from))
                .filter(|(k, _)| k != "wall_s" && k != "restarted_from")
                .collect()
        })
        .collect()
}

/// The uninterrupted sweep's table (run once, shared by the tests).
fn straight() -> &'static Vec<BTreeMap<String, String>> {
    static TABLE: OnceLock<Vec<BTreeMap<String, String>>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let dir = workdir("straight", 0.3);
        let run = proppant(
            &dir,
            &["sweep", "sweep.toml", "--out", "runs", "--jobs", "2"],
        );
        assert!(run.status.success(), "{run:?}");
        let t = table(&dir.join("runs/cases.csv"));
        assert_eq!(t.len(), 3);
        for row in &t {
            assert_eq!(row["status"], "done", "{row:?}");
            assert_eq!(row["error"], "");
            // the table holds the run's last series row: the end time, the particle count
            let time: f64 = row["final_time_s"].parse().unwrap();
            assert!((time - 0.3).abs() < 1e-5, "{row:?}");
            assert_eq!(row["final_particle_count"].parse::<f64>().unwrap(), 1.0);
            assert!(row["final_mean_velocity_z_m_s"].parse::<f64>().is_ok());
            assert_eq!(row["check_particle_count"], "1");
        }
        let e: Vec<&str> = t.iter().map(|r| r["e"].as_str()).collect();
        assert_eq!(e, ["0.5", "0.7", "0.9"]);
        // different restitutions, different final states
        assert_ne!(
            t[0]["final_kinetic_energy_J"],
            t[2]["final_kinetic_energy_J"]
        );
        t
    })
}

/// Processes whose command line mentions `needle` (Linux; elsewhere none are seen).
fn processes_mentioning(needle: &str) -> usize {
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return 0;
    };
    entries
        .flatten()
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .bytes()
                .all(|b| b.is_ascii_digit())
        })
        .filter_map(|e| std::fs::read(e.path().join("cmdline")).ok())
        .filter(|c| String::from_utf8_lossy(c).contains(needle))
        .count()
}

#[test]
fn a_killed_sweep_started_again_skips_finished_cases_and_resumes_from_the_checkpoint() {
    let expected = straight();
    let dir = workdir("killed", 0.3);
    let runs = dir.join("runs");
    let mut sweep = Command::new(env!("CARGO_BIN_EXE_proppant"))
        .args(["sweep", "sweep.toml", "--out", "runs", "--jobs", "1"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let first = runs.join("000_e=0.5");
    let second = runs.join("001_e=0.7");
    let start = Instant::now();
    // kill it once case 0 is done and case 1 has left a checkpoint
    while !(first.join("status.toml").exists()
        && proppant::sweep::layout::newest_checkpoint(&second.join("out")).is_some())
    {
        assert!(
            sweep.try_wait().unwrap().is_none(),
            "the sweep ended before it could be killed"
        );
        assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    }
    sweep.kill().unwrap(); // SIGKILL
    sweep.wait().unwrap();
    assert!(
        !second.join("status.toml").exists(),
        "case 1 finished before the kill"
    );
    // the killed sweep's run of case 1 died with it (PR_SET_PDEATHSIG on Linux)
    let needle = second.join("scene.toml").display().to_string();
    let gone = Instant::now();
    while processes_mentioning(&needle) > 0 {
        assert!(
            gone.elapsed() < Duration::from_secs(5),
            "case 1's run outlived the killed sweep"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let status_0 = std::fs::read_to_string(first.join("status.toml")).unwrap();
    let series_0 = std::fs::metadata(first.join("out/series.csv"))
        .unwrap()
        .modified()
        .unwrap();
    // started again: case 0 is skipped, case 1 restarts from its checkpoint
    let again = proppant(
        &dir,
        &["sweep", "sweep.toml", "--out", "runs", "--jobs", "1"],
    );
    assert!(again.status.success(), "{again:?}");
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(stderr.contains("1 finished before"), "{stderr}");
    assert!(stderr.contains("case 001_e=0.7: restart from"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(first.join("status.toml")).unwrap(),
        status_0
    );
    let series_0_after = std::fs::metadata(first.join("out/series.csv"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(series_0, series_0_after, "case 0 was run again");
    let status_1 = std::fs::read_to_string(second.join("status.toml")).unwrap();
    assert!(
        status_1.contains("restarted_from = \"checkpoint_"),
        "{status_1}"
    );
    // the restart is bit-identical: the same table as the uninterrupted sweep
    assert_eq!(&table(&runs.join("cases.csv")), expected);
    // a third start finds everything done and runs nothing
    let third = proppant(&dir, &["sweep", "sweep.toml", "--out", "runs"]);
    assert!(third.status.success(), "{third:?}");
    assert!(String::from_utf8_lossy(&third.stderr).contains("3 finished before, 0 to run"));
    // a changed sweep file is refused rather than mixed with the old cases
    std::fs::write(dir.join("sweep.toml"), sweep_text(0.31)).unwrap();
    let changed = proppant(&dir, &["sweep", "sweep.toml", "--out", "runs"]);
    assert_eq!(changed.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&changed.stderr).contains("000_e=0.5"));
}

#[test]
fn the_slurm_scripts_array_tasks_run_locally_give_the_same_table() {
    let expected = straight();
    let dir = workdir("slurm", 0.3);
    let written = proppant(
        &dir,
        &[
            "sweep",
            "sweep.toml",
            "--out",
            "runs",
            "--slurm",
            "--threads-per-run",
            "1",
            "--time",
            "00:10:00",
            "--mem",
            "1G",
            "--max-concurrent",
            "2",
        ],
    );
    assert!(written.status.success(), "{written:?}");
    let script_path = dir.join("runs/sweep.sbatch");
    let script = std::fs::read_to_string(&script_path).unwrap();
    for line in [
        "#!/bin/bash",
        "#SBATCH --array=0-2%2",
        "#SBATCH --cpus-per-task=1",
        "#SBATCH --time=00:10:00",
        "#SBATCH --mem=1G",
    ] {
        assert!(script.contains(line), "{line} missing:\n{script}");
    }
    // nothing ran yet
    assert!(!dir.join("runs/000_e=0.5/status.toml").exists());
    // the array tasks, as Slurm would start them (two at once, from another directory)
    let tasks: Vec<_> = (0..3)
        .map(|k| {
            Command::new("bash")
                .arg(&script_path)
                .env("SLURM_ARRAY_TASK_ID", k.to_string())
                .env_remove("PROPPANT")
                .current_dir(std::env::temp_dir())
                .output()
                .unwrap()
        })
        .collect();
    for t in &tasks {
        assert!(t.status.success(), "{t:?}");
    }
    // a task index outside the array is refused naming the range
    let bad = Command::new("bash")
        .arg(&script_path)
        .env("SLURM_ARRAY_TASK_ID", "3")
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("0..=2"),
        "{bad:?}"
    );
    let gathered = proppant(&dir, &["sweep", "collect", "runs"]);
    assert!(gathered.status.success(), "{gathered:?}");
    assert!(String::from_utf8_lossy(&gathered.stdout).contains("3 done"));
    assert_eq!(&table(&dir.join("runs/cases.csv")), expected);
}

#[test]
fn a_failed_case_is_recorded_with_its_error_and_the_others_run() {
    let dir = workdir("failed", 0.02);
    let sweep = Sweep::load(&dir.join("sweep.toml")).unwrap();
    let runs = dir.join("runs");
    let manifest = sweep.write(&runs).unwrap();
    // break case 1's scene after validation, as a run-time failure would
    let scene = runs.join("001_e=0.7/scene.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(
        &scene,
        text.replace("restitution = 0.7", "restitution = 7.0"),
    )
    .unwrap();
    let options = local::LocalOptions {
        exe: PathBuf::from(env!("CARGO_BIN_EXE_proppant")),
        threads_per_run: 1,
        jobs: Some(2),
        retry_failed: false,
        progress: false,
    };
    let summary = local::run(&runs, &manifest, &options).unwrap();
    assert_eq!((summary.done, summary.failed, summary.skipped), (2, 1, 0));
    let t = table(&runs.join(collect::TABLE));
    let status: Vec<&str> = t.iter().map(|r| r["status"].as_str()).collect();
    assert_eq!(status, ["done", "failed", "done"]);
    assert!(
        t[1]["error"].contains("materials[0].restitution") && t[1]["error"].contains('7'),
        "{:?}",
        t[1]
    );
    assert_eq!(t[1]["final_time_s"], "");
    // started again, the failure is kept; with retry_failed (scene fixed) it runs
    let again = local::run(&runs, &Manifest::read(&runs).unwrap(), &options).unwrap();
    assert_eq!((again.done, again.failed, again.skipped), (2, 1, 3));
    std::fs::write(&scene, text).unwrap();
    let retried = local::run(
        &runs,
        &manifest,
        &local::LocalOptions {
            retry_failed: true,
            ..options
        },
    )
    .unwrap();
    assert_eq!((retried.done, retried.failed), (3, 0));
}

#[test]
fn the_example_sweeps_expand_and_validate() {
    let mut seen = 0;
    for entry in std::fs::read_dir(example("")).unwrap().flatten() {
        let path = entry.path();
        if path.to_string_lossy().ends_with("_sweep.toml") {
            let s = Sweep::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(s.cases().len() > 1, "{}", path.display());
            seen += 1;
        }
    }
    assert!(seen >= 1);
}
