//! The report: `summary.csv` (columns fixed by DESIGN.md), `REPORT.md`, and one
//! SVG per figure, rebuilt from the per-benchmark results stored in
//! `<out>/results/<name>.json`, always in registry order, so parallel test
//! threads produce the same report however they interleave.

use super::figure::{render_svg, Figure, Series, SeriesStyle};
use super::runner::sanitize;
use super::{benchmarks, BenchmarkResult, Row};
use proppant::{Error, Result};
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The exact header of `summary.csv`; automated checks read it.
pub const SUMMARY_HEADER: &str =
    "benchmark,case,resolution,metric,value,reference,error_pct,tolerance_pct,wall_s,passed";

static REPORT_LOCK: Mutex<()> = Mutex::new(());

fn io_err(path: &Path, e: impl ToString) -> Error {
    Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    }
}

/// Store one benchmark's result under `out/results/` and rebuild the report
/// from every stored result of a registered benchmark.
pub fn record_and_rebuild(result: &BenchmarkResult, out: &Path) -> Result<()> {
    let _guard = REPORT_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let dir = out.join("results");
    fs::create_dir_all(&dir).map_err(|e| io_err(&dir, e))?;
    let path = dir.join(format!("{}.json", result.name));
    let tmp = dir.join(format!(".{}.json.tmp", result.name));
    let json = serde_json::to_string_pretty(result).map_err(|e| io_err(&path, e))?;
    fs::write(&tmp, json).map_err(|e| io_err(&tmp, e))?;
    fs::rename(&tmp, &path).map_err(|e| io_err(&path, e))?;
    rebuild(out)
}

/// Load the stored results of registered benchmarks, in registry order.
pub fn load_results(out: &Path) -> Result<Vec<BenchmarkResult>> {
    let mut results = Vec::new();
    for bench in benchmarks::all() {
        let path = out.join("results").join(format!("{}.json", bench.name()));
        if !path.exists() {
            continue;
        }
        let text = fs::read_to_string(&path).map_err(|e| io_err(&path, e))?;
        match serde_json::from_str::<BenchmarkResult>(&text) {
            Ok(r) => results.push(r),
            Err(e) => eprintln!(
                "warning: ignoring unreadable stored result {}: {}",
                path.display(),
                e
            ),
        }
    }
    Ok(results)
}

/// Rewrite `summary.csv`, `REPORT.md` and the SVGs from the stored results.
pub fn rebuild(out: &Path) -> Result<()> {
    let results = load_results(out)?;
    fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    write_summary(&out.join("summary.csv"), &results)?;
    let mut md = String::new();
    write_header(&mut md, &results);
    for r in &results {
        write_section(&mut md, r, out)?;
    }
    let path = out.join("REPORT.md");
    fs::write(&path, md).map_err(|e| io_err(&path, e))?;
    Ok(())
}

fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 {
            "inf".to_string()
        } else {
            "-inf".to_string()
        }
    } else {
        format!("{}", v)
    }
}

/// Write the summary CSV with exactly [`SUMMARY_HEADER`].
pub fn write_summary(path: &Path, results: &[BenchmarkResult]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).map_err(|e| io_err(path, e))?;
    w.write_record(SUMMARY_HEADER.split(','))
        .map_err(|e| io_err(path, e))?;
    for r in results {
        for row in &r.rows {
            w.write_record([
                row.benchmark.clone(),
                row.case.clone(),
                row.resolution.clone(),
                row.metric.clone(),
                fmt_num(row.value),
                fmt_num(row.reference),
                fmt_num(row.error_pct),
                fmt_num(row.tolerance_pct),
                format!("{:.4}", row.wall_s),
                row.passed.to_string(),
            ])
            .map_err(|e| io_err(path, e))?;
        }
    }
    w.flush().map_err(|e| io_err(path, e))?;
    Ok(())
}

fn git_commit() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".to_string())
}

/// UTC date-time from the system clock (civil-from-days, Howard Hinnant's algorithm).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + if month <= 2 { 1 } else { 0 };
    format!(
        "{:04}-{:02}-{:02} {:02}:{:02}:{:02} UTC",
        year,
        month,
        day,
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

fn write_header(md: &mut String, results: &[BenchmarkResult]) {
    let tier = results.first().map(|r| r.tier.as_str()).unwrap_or("quick");
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let total: f64 = results
        .iter()
        .flat_map(|r| r.resolutions.iter().map(|x| x.2))
        .sum();
    let rows: usize = results.iter().map(|r| r.rows.len()).sum();
    let failed: usize = results
        .iter()
        .map(|r| r.rows.iter().filter(|x| !x.passed).count())
        .sum();
    let _ = writeln!(md, "# proppant V&V report — tier `{}`\n", tier);
    let _ = writeln!(md, "| | |\n|---|---|");
    let _ = writeln!(md, "| git commit | `{}` |", git_commit());
    let _ = writeln!(md, "| date | {} |", utc_now());
    let _ = writeln!(md, "| tier | {} |", tier);
    let _ = writeln!(md, "| cores | {} |", cores);
    let _ = writeln!(md, "| total wall time | {:.1} s |", total);
    let _ = writeln!(md, "| rows | {} ({} failed) |\n", rows, failed);
    let _ = writeln!(
        md,
        "Columns of `summary.csv`: `{}`. `error_pct` is `100|value-reference|/|reference|` unless the metric says `abs`; \
         `tolerance_pct = inf` marks a row reported as measured, not gated. Wall times are of the run that produced the row \
         (tests run benchmarks in parallel threads, so they include contention).\n",
        SUMMARY_HEADER
    );
    let _ = writeln!(
        md,
        "| benchmark | seed | rows | failed | wall s |\n|---|---|---|---|---|"
    );
    for r in results {
        let f = r.rows.iter().filter(|x| !x.passed).count();
        let w: f64 = r.resolutions.iter().map(|x| x.2).sum();
        let _ = writeln!(
            md,
            "| [{}](#{}) | {} | {} | {} | {:.1} |",
            r.name,
            r.name,
            r.seed_section,
            r.rows.len(),
            f,
            w
        );
    }
    md.push('\n');
    write_known_failures(md, results);
}

/// The known failures of the gate ([`crate::gate::KNOWN_FAILURES`]) with the error each was
/// measured at, its ceiling and its value in this report.
fn write_known_failures(md: &mut String, results: &[BenchmarkResult]) {
    let tier = results.first().map_or(crate::Tier::Quick, |r| r.tier);
    let known: Vec<_> = crate::gate::KNOWN_FAILURES
        .iter()
        .filter(|k| k.tier == tier)
        .collect();
    if known.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "Known failures: rows that do not meet their bar yet. Each is gated against a ceiling at most \
         10 % above the error it was measured at; above it the gate fails.\n"
    );
    let _ = writeln!(
        md,
        "| benchmark | case | resolution | metric | bar | measured when listed | ceiling | now | within ceiling | why |\n\
         |---|---|---|---|---|---|---|---|---|---|"
    );
    for k in known {
        let row = results
            .iter()
            .flat_map(|r| r.rows.iter())
            .find(|r| k.matches(r));
        let (bar, now, within) = match row {
            Some(r) => (
                format!("{}", r.tolerance_pct),
                format!("{:.4}", r.error_pct),
                if r.error_pct <= k.ceiling {
                    "yes"
                } else {
                    "**no**"
                }
                .to_string(),
            ),
            None => ("-".into(), "not run".into(), "-".into()),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            k.benchmark,
            k.case,
            k.resolution,
            k.metric,
            bar,
            k.measured_error,
            k.ceiling,
            now,
            within,
            k.reason
        );
    }
    md.push('\n');
}

/// Mean error of one metric at one resolution.
struct ErrorPoint {
    label: String,
    size: f64,
    wall_s: f64,
    mean_error: f64,
}

/// Mean error per (metric, resolution), over cases, for the error-vs-run-time plot.
fn error_by_metric(r: &BenchmarkResult) -> Vec<(String, Vec<ErrorPoint>)> {
    let mut metrics: Vec<String> = Vec::new();
    for row in &r.rows {
        if !metrics.contains(&row.metric) && row.metric != "run-error" {
            metrics.push(row.metric.clone());
        }
    }
    metrics
        .into_iter()
        .map(|m| {
            let pts = r
                .resolutions
                .iter()
                .filter_map(|(label, size, wall)| {
                    let errs: Vec<f64> = r
                        .rows
                        .iter()
                        .filter(|x| {
                            x.metric == m && &x.resolution == label && x.error_pct.is_finite()
                        })
                        .map(|x| x.error_pct)
                        .collect();
                    if errs.is_empty() {
                        return None;
                    }
                    Some(ErrorPoint {
                        label: label.clone(),
                        size: *size,
                        wall_s: *wall,
                        mean_error: errs.iter().sum::<f64>() / errs.len() as f64,
                    })
                })
                .collect();
            (m, pts)
        })
        .collect()
}

/// Least-squares slope of log(error) against log(size): the observed order.
pub fn observed_order(points: &[(f64, f64)]) -> Option<f64> {
    let (log_size, log_error): (Vec<f64>, Vec<f64>) = points
        .iter()
        .filter(|(s, e)| *s > 0.0 && *e > 0.0 && s.is_finite() && e.is_finite())
        .map(|(s, e)| (s.ln(), e.ln()))
        .unzip();
    if log_size.len() < 3 {
        return None;
    }
    proppant::analysis::linear_fit(&log_size, &log_error)
        .ok()
        .map(|fit| fit.slope)
}

fn write_svg(out: &Path, file: &str, fig: &Figure) -> Result<()> {
    let svg = render_svg(fig).map_err(|e| io_err(&out.join(file), e))?;
    let path: PathBuf = out.join(file);
    fs::write(&path, svg).map_err(|e| io_err(&path, e))
}

fn write_section(md: &mut String, r: &BenchmarkResult, out: &Path) -> Result<()> {
    let status = if r.passed() { "PASS" } else { "FAIL" };
    let _ = writeln!(md, "## {}\n", r.name);
    let _ = writeln!(md, "**{}** — seed section {}.\n", status, r.seed_section);
    let _ = writeln!(md, "{}\n", r.description);
    let _ = writeln!(md, "References:\n");
    for rf in &r.references {
        let _ = writeln!(md, "- {} — {}", rf.name, rf.source);
    }
    md.push('\n');
    for n in &r.notes {
        let _ = writeln!(md, "> {}\n", n);
    }
    for e in &r.errors {
        let _ = writeln!(md, "> **run error**: {}\n", e);
    }
    let _ = writeln!(
        md,
        "| case | resolution | metric | value | reference | error % | tol % | wall s | passed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for row in &r.rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.6} | {:.6} | {:.3} | {} | {:.2} | {} |",
            row.case,
            row.resolution,
            row.metric,
            row.value,
            row.reference,
            row.error_pct,
            if row.tolerance_pct.is_infinite() {
                "—".to_string()
            } else {
                format!("{}", row.tolerance_pct)
            },
            row.wall_s,
            if row.passed { "yes" } else { "**no**" }
        );
    }
    md.push('\n');
    for fig in &r.figures {
        let file = format!("{}-{}.svg", r.name, sanitize(&fig.id));
        write_svg(out, &file, fig)?;
        let _ = writeln!(md, "![{}]({})\n", fig.title, file);
    }
    // Error against run time, one series per metric, log-log.
    let by_metric = error_by_metric(r);
    let mut fig = Figure::new(
        "error-vs-runtime",
        &format!("{}: error against run time", r.name),
        "wall time [s]",
        "mean error [%] (abs for *abs* metrics)",
    )
    .log_log();
    let _ = writeln!(
        md,
        "| metric | resolution | wall s | mean error | observed order |\n|---|---|---|---|---|"
    );
    for (m, pts) in &by_metric {
        let order = observed_order(
            &pts.iter()
                .map(|p| (p.size, p.mean_error))
                .collect::<Vec<_>>(),
        );
        for (k, p) in pts.iter().enumerate() {
            let ord = if k == 0 {
                order
                    .map(|o| format!("{:.2}", o))
                    .unwrap_or_else(|| "—".to_string())
            } else {
                String::new()
            };
            let _ = writeln!(
                md,
                "| {} | {} | {:.3} | {:.4} | {} |",
                m, p.label, p.wall_s, p.mean_error, ord
            );
        }
        fig.series.push(Series::new(
            m.clone(),
            pts.iter()
                .map(|p| (p.wall_s.max(1e-6), p.mean_error.max(1e-12)))
                .collect(),
            SeriesStyle::LineMarkers,
        ));
    }
    md.push('\n');
    let file = format!("{}-error-vs-runtime.svg", r.name);
    write_svg(out, &file, &fig)?;
    let _ = writeln!(md, "![error against run time]({})\n", file);
    if !r.stage_seconds.is_empty() {
        let _ = writeln!(md, "| stage | wall s |\n|---|---|");
        for (s, t) in &r.stage_seconds {
            let _ = writeln!(md, "| {} | {:.3} |", s, t);
        }
        md.push('\n');
    }
    Ok(())
}

/// Make sure nothing unexpected happens to rows of a result (used by tests).
pub fn failed_rows(r: &BenchmarkResult) -> Vec<&Row> {
    r.rows.iter().filter(|x| !x.passed).collect()
}
