//! A benchmark scene run by the `proppant run` binary gives the value the V&V suite reports
//! for it (issue 16: the benchmarks go through the same scene build and driver as a user's
//! run). The scene is the terminal-velocity benchmark's own file
//! (`validation/benchmarks/terminal_velocity/scene.toml`, the quick case x/d = 6.66, Model A,
//! Di Felice, divided void fraction, about a second of run time); its `series.csv` has one row
//! per CFD step, whose `mean_velocity_z_m_s` is the one particle's velocity. The benchmark's
//! metric is the mean settling speed -v_z over the last half of the CFD steps (the initial
//! state excluded; `settling_statistics` in the benchmark's `mod.rs`), and the test requires
//! exactly the digits `proppant vv` printed for that row in the committed
//! `reports/quick/summary.csv`.

use std::path::Path;
use std::process::Command;

/// Column `name` of a CSV header line.
fn column(header: &str, name: &str) -> usize {
    header
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {header}"))
}

#[test]
fn terminal_velocity_scene_via_proppant_run_gives_the_vv_value() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = root.join("validation/benchmarks/terminal_velocity/scene.toml");
    let out = std::env::temp_dir().join(format!(
        "proppant-benchmark-scene-run-{}",
        std::process::id()
    ));
    let run = Command::new(env!("CARGO_BIN_EXE_proppant"))
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("start proppant run");
    assert!(
        run.status.success(),
        "proppant run failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let series = std::fs::read_to_string(out.join("series.csv")).expect("series.csv");
    let _ = std::fs::remove_dir_all(&out);
    let mut lines = series.lines();
    let header = lines.next().expect("a header");
    let (t_col, v_col) = (
        column(header, "time_s"),
        column(header, "mean_velocity_z_m_s"),
    );
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[t_col].parse().unwrap(), f[v_col].parse().unwrap())
        })
        .collect();
    assert_eq!(rows[0].0, 0.0, "the first row is the initial state");
    // one row per CFD step after the initial state: 0.12 s / 2e-4 s = 600
    let speed: Vec<f64> = rows[1..].iter().map(|(_, v)| -v).collect();
    assert_eq!(speed.len(), 600, "one row per CFD step");
    let tail = &speed[speed.len() / 2..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;

    let summary =
        std::fs::read_to_string(root.join("reports/quick/summary.csv")).expect("the quick report");
    let mut lines = summary.lines();
    let header = lines.next().expect("a header");
    let cols = ["benchmark", "case", "resolution", "metric", "value"].map(|c| column(header, c));
    let reported = lines
        .map(|l| l.split(',').collect::<Vec<&str>>())
        .find(|f| {
            f[cols[0]] == "terminal-velocity"
                && f[cols[1]] == "model-a-difelice-divided"
                && f[cols[2]] == "x/d=6.66"
                && f[cols[3]] == "terminal-velocity"
        })
        .map(|f| f[cols[4]].to_string())
        .expect("the row in reports/quick/summary.csv");
    assert_eq!(
        format!("{mean}"),
        reported,
        "proppant run's settling speed against the value proppant vv reported"
    );
    assert!(
        (mean - 0.0375).abs() < 0.002,
        "a settling speed near v_t: {mean}"
    );
}
