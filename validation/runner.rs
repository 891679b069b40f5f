//! Runs a benchmark over the resolutions of a tier, timing each, with progress
//! on stderr (benchmark, case, resolution, elapsed, ETA).

use super::{Benchmark, BenchmarkResult, Progress, Row, Tier};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Progress printed on stderr, at most one line every two seconds.
pub struct StderrProgress {
    benchmark: String,
    resolution: String,
    position: String,
    started: Instant,
    last: Mutex<Option<Instant>>,
}

impl StderrProgress {
    fn new(benchmark: &str, resolution: &str, index: usize, count: usize) -> Self {
        Self {
            benchmark: benchmark.to_string(),
            resolution: resolution.to_string(),
            position: format!("{}/{}", index + 1, count),
            started: Instant::now(),
            last: Mutex::new(None),
        }
    }
}

impl Progress for StderrProgress {
    fn update(&self, case: &str, fraction: f64) {
        let now = Instant::now();
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = *last {
            if now.duration_since(t) < Duration::from_secs(2) && fraction < 1.0 {
                return;
            }
        }
        *last = Some(now);
        let elapsed = now.duration_since(self.started).as_secs_f64();
        let eta = if fraction > 1e-6 {
            format!("{:.1}s", elapsed * (1.0 - fraction) / fraction)
        } else {
            "?".to_string()
        };
        eprintln!(
            "[{}] resolution {} ({}) case {} {:.0}% elapsed {:.1}s ETA {}",
            self.benchmark,
            self.resolution,
            self.position,
            case,
            100.0 * fraction.clamp(0.0, 1.0),
            elapsed,
            eta
        );
    }
}

/// Run every resolution of `tier`. A resolution that returns an error is
/// recorded as a failed row (metric `run-error`), never hidden.
pub fn run_benchmark(bench: &dyn Benchmark, tier: Tier) -> BenchmarkResult {
    let resolutions = bench.resolutions(tier);
    let mut result = BenchmarkResult {
        seed_section: bench.seed_section().to_string(),
        description: bench.description().to_string(),
        references: bench.references(),
        commit: git_commit(),
        seed_errors: bench.seed_errors(),
        ..BenchmarkResult::empty(bench.name(), tier)
    };
    let total_start = Instant::now();
    for (k, res) in resolutions.iter().enumerate() {
        let progress = StderrProgress::new(bench.name(), &res.label, k, resolutions.len());
        let remaining = resolutions.len() - k;
        eprintln!(
            "[{}] starting resolution {} ({}/{}), {:.1}s elapsed in this benchmark, {} resolution(s) to go",
            bench.name(),
            res.label,
            k + 1,
            resolutions.len(),
            total_start.elapsed().as_secs_f64(),
            remaining
        );
        let t0 = Instant::now();
        // run inside the thread pool: the solvers' parallel stages then start from a pool
        // thread instead of handing every step to the pool and back (a thread switch per step)
        let outcome = rayon::scope(|_| bench.run(tier, res, &progress));
        let wall_s = t0.elapsed().as_secs_f64();
        result
            .resolutions
            .push((res.label.clone(), res.size, wall_s));
        match outcome {
            Ok(out) => {
                for m in out.measurements {
                    let passed = m.passed();
                    result.rows.push(Row {
                        benchmark: bench.name().to_string(),
                        case: m.case,
                        resolution: res.label.clone(),
                        metric: m.metric,
                        value: m.value,
                        reference: m.reference,
                        error_pct: m.error_pct,
                        tolerance_pct: m.tolerance_pct,
                        wall_s: m.wall_s.unwrap_or(wall_s),
                        passed,
                    });
                }
                for mut f in out.figures {
                    f.id = format!("{}-{}", f.id, sanitize(&res.label));
                    result.figures.push(f);
                }
                for n in out.notes {
                    if !result.notes.contains(&n) {
                        result.notes.push(n);
                    }
                }
                for (stage, s) in out.stage_seconds {
                    result
                        .stage_seconds
                        .push((format!("{} @ {}", stage, res.label), s));
                }
            }
            Err(e) => {
                let msg = format!("resolution {}: {}", res.label, e);
                eprintln!("[{}] ERROR {}", bench.name(), msg);
                result.rows.push(Row {
                    benchmark: bench.name().to_string(),
                    case: "all".to_string(),
                    resolution: res.label.clone(),
                    metric: "run-error".to_string(),
                    value: f64::NAN,
                    reference: f64::NAN,
                    error_pct: f64::NAN,
                    tolerance_pct: 0.0,
                    wall_s,
                    passed: false,
                });
                result.errors.push(msg);
            }
        }
        eprintln!(
            "[{}] resolution {} done in {:.2}s",
            bench.name(),
            res.label,
            wall_s
        );
    }
    let summary = bench.summary_figures(&result.rows);
    result.figures.extend(summary);
    result
}

/// Whether `stored` (a result of `bench` read from the output directory) can stand in for
/// running `bench` again at `tier` with the code of `commit` (`vv --resume`): the same
/// benchmark and tier, the same commit as [`git_commit`] gives now (a `-dirty` commit
/// matches only a `-dirty` one of the same HEAD: uncommitted edits themselves are not
/// compared), and the same resolutions as the benchmark has today. `Err` says why not.
/// Results from outside a git checkout (`unknown`) are never reused.
pub fn resumable(
    stored: &BenchmarkResult,
    bench: &dyn Benchmark,
    tier: Tier,
    commit: &str,
) -> Result<(), String> {
    if stored.name != bench.name() {
        return Err(format!(
            "the stored result is of benchmark {}, not {}",
            stored.name,
            bench.name()
        ));
    }
    if stored.tier != tier {
        return Err(format!(
            "the stored result is of tier {}, this run is {}",
            stored.tier.as_str(),
            tier.as_str()
        ));
    }
    if commit == "unknown" || commit.is_empty() {
        return Err("the commit of this build is unknown (not a git checkout)".into());
    }
    if stored.commit != commit {
        let theirs = if stored.commit.is_empty() {
            "not recorded"
        } else {
            &stored.commit
        };
        return Err(format!(
            "the stored result is of commit {theirs}, this build is {commit}"
        ));
    }
    let labels = |r: &[(String, f64, f64)]| r.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    let today: Vec<String> = bench
        .resolutions(tier)
        .into_iter()
        .map(|r| r.label)
        .collect();
    if labels(&stored.resolutions) != today {
        return Err(format!(
            "the stored resolutions {:?} differ from the benchmark's {:?}",
            labels(&stored.resolutions),
            today
        ));
    }
    Ok(())
}

/// File-name-safe version of a label (`x/d=3.33` -> `x_d_3.33`).
pub fn sanitize(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The commit of the working tree (`git rev-parse --short HEAD`), with a `-dirty` suffix when
/// a tracked file outside `reports/` has uncommitted changes (a run rewrites its own report),
/// or "unknown" outside a git checkout.
pub fn git_commit() -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(head) = git(&["rev-parse", "--short=7", "HEAD"]) else {
        return "unknown".to_string();
    };
    let changed = git(&[
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
        ".",
        ":(exclude)reports",
    ]);
    match changed {
        Some(c) if !c.is_empty() => format!("{head}-dirty"),
        _ => head,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{benchmarks, Resolution};

    fn stored(tier: Tier, commit: &str) -> (Box<dyn Benchmark>, BenchmarkResult) {
        let bench = benchmarks::by_name("fractal-profile").expect("registered");
        let resolutions = bench
            .resolutions(tier)
            .into_iter()
            .map(|Resolution { label, size }| (label, size, 1.0))
            .collect();
        let result = BenchmarkResult {
            commit: commit.to_string(),
            resolutions,
            ..BenchmarkResult::empty(bench.name(), tier)
        };
        (bench, result)
    }

    #[test]
    fn a_stored_result_is_reused_only_for_the_same_tier_commit_and_resolutions() {
        let (bench, r) = stored(Tier::Quick, "abc1234");
        assert_eq!(
            resumable(&r, bench.as_ref(), Tier::Quick, "abc1234"),
            Ok(())
        );
        let why = resumable(&r, bench.as_ref(), Tier::Full, "abc1234").unwrap_err();
        assert!(why.contains("tier quick"), "{why}");
        let why = resumable(&r, bench.as_ref(), Tier::Quick, "abc1235").unwrap_err();
        assert!(why.contains("commit abc1234"), "{why}");
        let why = resumable(&r, bench.as_ref(), Tier::Quick, "abc1234-dirty").unwrap_err();
        assert!(why.contains("commit abc1234,"), "{why}");
        let (bench, r) = stored(Tier::Quick, "unknown");
        assert!(resumable(&r, bench.as_ref(), Tier::Quick, "unknown").is_err());
        let (bench, mut r) = stored(Tier::Quick, "");
        assert!(resumable(&r, bench.as_ref(), Tier::Quick, "abc1234")
            .unwrap_err()
            .contains("not recorded"));
        r.commit = "abc1234".into();
        r.resolutions.pop();
        let why = resumable(&r, bench.as_ref(), Tier::Quick, "abc1234").unwrap_err();
        assert!(why.contains("resolutions"), "{why}");
        r.name = "dem-contact".into();
        assert!(resumable(&r, bench.as_ref(), Tier::Quick, "abc1234").is_err());
    }
}
