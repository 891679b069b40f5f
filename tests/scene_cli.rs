//! `proppant run` and `proppant check` from the command line: exit 0 on success,
//! non-zero with a message naming the file on failure.

use std::path::Path;
use std::process::Command;

fn proppant(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_proppant"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_prints_the_derived_quantities() {
    let (code, stdout, stderr) = proppant(&["check", "examples/rebound_drop.toml"]);
    assert_eq!(code, 0, "{stderr}");
    for needle in [
        "particles      1",
        "cells          0",
        "T_Rayleigh",
        "DEM dt",
        "limited by",
    ] {
        assert!(stdout.contains(needle), "no {needle:?} in\n{stdout}");
    }
    let (code, stdout, _) = proppant(&["check", "examples/settling_unresolved.toml"]);
    assert_eq!(code, 0);
    for needle in [
        "cells          125 (5 x 5 x 5)",
        "Re_p           6.",
        "St ",
        "CFD dt",
    ] {
        assert!(stdout.contains(needle), "no {needle:?} in\n{stdout}");
    }
}

#[test]
fn check_refuses_what_the_run_refuses_and_gives_a_fluid_only_step() {
    // a periodic x axis 1 mm long holds fewer than 3 neighbour cells of a 0.5 mm grain:
    // the run's first neighbour build refuses it, and check must say so before any run
    let dir = std::env::temp_dir().join(format!("proppant-cli-periodic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let short = dir.join("short_periodic.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rebound_drop.toml"),
    )
    .unwrap()
    .replace("size = [8e-3, 8e-3, 8e-3]", "size = [1e-3, 8e-3, 8e-3]")
    .replace(
        "particle_boundary = [\"reflect\", \"reflect\", \"reflect\"]",
        "particle_boundary = [\"periodic\", \"reflect\", \"reflect\"]",
    )
    .replace("[[4e-3, 4e-3, 4.5e-3]]", "[[0.5e-3, 4e-3, 4.5e-3]]");
    std::fs::write(&short, text).unwrap();
    let short_s = short.display().to_string();
    for cmd in ["check", "run"] {
        let out_dir = dir.join("o").display().to_string();
        let args: Vec<&str> = if cmd == "run" {
            vec![cmd, &short_s, "--out", &out_dir]
        } else {
            vec![cmd, &short_s]
        };
        let (code, _, stderr) = proppant(&args);
        assert_ne!(code, 0, "{cmd} accepted a periodic axis of 1 mm");
        assert!(stderr.contains("periodic axis 0"), "{cmd}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(dir);

    // a lid-driven cavity starts at rest: its automatic step comes from the lid speed
    let (code, stdout, stderr) = proppant(&[
        "check",
        "validation/benchmarks/fluid_verification/cavity_re100.toml",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let line = stdout.lines().find(|l| l.starts_with("CFD dt")).unwrap();
    assert!(
        !line.contains(" inf ") && !line.contains("NO velocity"),
        "{line}"
    );
}

#[test]
fn failures_exit_non_zero_with_a_message() {
    let (code, _, stderr) = proppant(&["run", "no/such/scene.toml"]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("error") && stderr.contains("no/such/scene.toml"),
        "{stderr}"
    );

    let dir = std::env::temp_dir().join(format!("proppant-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rebound_drop.toml"),
    )
    .unwrap()
    .replace("diameter = 5e-4", "diameter = 0.0");
    std::fs::write(&bad, text).unwrap();
    let bad_s = bad.display().to_string();
    for cmd in ["run", "check"] {
        let (code, _, stderr) = proppant(
            &[cmd, &bad_s, "--out", dir.join("o").to_str().unwrap()]
                [..if cmd == "run" { 4 } else { 2 }],
        );
        assert_ne!(code, 0);
        assert!(
            stderr.contains("bad.toml")
                && stderr.contains("particles[0].diameter")
                && stderr.contains("> 0"),
            "{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn run_writes_outputs_and_exits_zero() {
    let dir = std::env::temp_dir().join(format!("proppant-cli-run-{}", std::process::id()));
    let (code, stdout, stderr) = proppant(&[
        "run",
        "examples/rebound_drop.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("steps"), "{stdout}");
    // the final progress line is printed on stderr when it is not a terminal
    assert!(
        stderr.contains("steps/s") && stderr.contains("ETA"),
        "{stderr}"
    );
    for f in [
        "run.toml",
        "series.csv",
        "stages.csv",
        "particles.pvd",
        "checkpoint.bin",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    // where the wall time went: the DEM's stages, the driver's overhead and the output,
    // summing to the run's wall time
    let stages = std::fs::read_to_string(dir.join("stages.csv")).unwrap();
    assert!(stages.starts_with("stage,wall_s,share\n"), "{stages}");
    for stage in [
        "DEM pair contacts",
        "DEM wall contacts",
        "output, checkpoints and progress",
    ] {
        assert!(stages.contains(stage), "no {stage:?} in {stages}");
    }
    let share: f64 = stages
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
        .sum();
    assert!((share - 1.0).abs() < 1e-3, "shares sum to {share}");
    assert!(
        stdout.contains("time per stage") && stdout.contains("neighbour-list builds"),
        "{stdout}"
    );
    let (code, _, stderr) = proppant(&[
        "run",
        "examples/rebound_drop.toml",
        "--out",
        dir.to_str().unwrap(),
        "--restart",
        dir.join("checkpoint.bin").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "restart at the end time is a no-op run: {stderr}");
    let _ = std::fs::remove_dir_all(dir);
}
