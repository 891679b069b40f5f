//! `proppant-vv --resume` continues a killed run without redoing finished benchmarks: a
//! benchmark whose result is stored for the same tier and commit is loaded and gated, not
//! rerun, and the report is written from all stored results; a stored result of another
//! commit is rerun. Uses the cheapest benchmark (fractal-profile, about a second).

use proppant_validation::{runner, BenchmarkResult};
use std::path::Path;
use std::process::Command;

fn vv(out: &Path, extra: &[&str]) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_proppant-vv"))
        .args(["--only", "fractal-profile", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn resume_loads_a_finished_benchmark_of_the_same_commit_and_reruns_another_commits() {
    let out = std::env::temp_dir().join(format!("proppant-vv-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let json = out.join("results").join("fractal-profile.json");
    let (ok, log) = vv(&out, &[]);
    assert!(ok, "{log}");
    let first = std::fs::read_to_string(&json).unwrap();
    std::fs::remove_file(out.join("REPORT.md")).unwrap();

    let commit = runner::git_commit();
    let (ok, log) = vv(&out, &["--resume"]);
    assert!(ok, "{log}");
    if commit == "unknown" {
        // outside a git checkout nothing is reused
        assert!(log.contains("not resumed"), "{log}");
    } else {
        assert!(
            log.contains("[fractal-profile] resumed: loaded")
                && !log.contains("starting resolution"),
            "{log}"
        );
        // not rerun: the stored result (with its wall times) is untouched
        assert_eq!(std::fs::read_to_string(&json).unwrap(), first);
    }
    let report = std::fs::read_to_string(out.join("REPORT.md")).expect("the report is rewritten");
    assert!(report.contains("fractal-profile"));

    // a result of another commit is not reused
    let mut other: BenchmarkResult = serde_json::from_str(&first).unwrap();
    other.commit = "0000000".into();
    std::fs::write(&json, serde_json::to_string_pretty(&other).unwrap()).unwrap();
    let (ok, log) = vv(&out, &["--resume"]);
    assert!(ok, "{log}");
    assert!(
        log.contains("not resumed (the stored result is of commit 0000000")
            && log.contains("starting resolution"),
        "{log}"
    );
    let rerun: BenchmarkResult =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(rerun.commit, commit);
    let _ = std::fs::remove_dir_all(&out);
}
