//! The report: `summary.csv` (columns fixed by DESIGN.md), `REPORT.md`, and one
//! SVG per figure, rebuilt from the per-benchmark results stored in
//! `<out>/results/<name>.json`, always in registry order, so parallel test
//! threads produce the same report however they interleave.

use super::figure::{
    pareto_front, render_cost_svg, render_svg, CostFigure, CostPanel, CostPoint, CostSeries,
    Figure, GateLine,
};
use super::runner::{git_commit, sanitize};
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
            Ok(mut r) => {
                // Results stored before the field existed: the seed's errors are constants
                // of the benchmark, so take them from it.
                if r.seed_errors.is_empty() {
                    r.seed_errors = bench.seed_errors();
                }
                results.push(r)
            }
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
    write_report(out, &results)
}

/// Write `summary.csv`, `REPORT.md` and the SVGs of `results` into `out`.
pub fn write_report(out: &Path, results: &[BenchmarkResult]) -> Result<()> {
    fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    write_summary(&out.join("summary.csv"), results)?;
    let mut md = String::new();
    write_header(&mut md, results);
    for r in results {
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
    let mut ran_at: Vec<&str> = results
        .iter()
        .map(|r| {
            if r.commit.is_empty() {
                "not recorded"
            } else {
                r.commit.as_str()
            }
        })
        .collect();
    ran_at.sort_unstable();
    ran_at.dedup();
    let _ = writeln!(md, "| results of commit | `{}` |", ran_at.join("`, `"));
    let _ = writeln!(md, "| report written at commit | `{}` |", git_commit());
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
    write_accuracy_cost(md, results);
    md.push('\n');
    write_known_failures(md, results);
}

/// The largest relative error (per cent) among `rows`, if any is finite.
fn largest_error<'a>(rows: impl Iterator<Item = &'a Row>) -> Option<f64> {
    rows.filter(|x| !is_abs_metric(&x.metric) && x.error_pct.is_finite())
        .map(|x| x.error_pct)
        .fold(None, |m: Option<f64>, e| Some(m.map_or(e, |m| m.max(e))))
}

/// One line of the accuracy-cost summary.
struct AccuracyCost {
    /// Cheapest resolution at which every gated row passes: label, largest error, wall s.
    cheapest_passing: Option<(String, Option<f64>, f64)>,
    /// Finest resolution: label, largest error of its accuracy rows, wall s.
    dearest: Option<(String, Option<f64>, f64)>,
}

fn rows_at<'a>(r: &'a BenchmarkResult, label: &'a str) -> impl Iterator<Item = &'a Row> {
    r.rows.iter().filter(move |x| x.resolution == label)
}

fn accuracy_cost(r: &BenchmarkResult) -> AccuracyCost {
    let plotted = plotted_metrics(r);
    let mut by_cost: Vec<&(String, f64, f64)> = r.resolutions.iter().collect();
    by_cost.sort_by(|a, b| a.2.total_cmp(&b.2));
    let cheapest_passing = by_cost
        .iter()
        .find(|(label, _, _)| {
            let gated: Vec<&Row> = rows_at(r, label)
                .filter(|x| x.tolerance_pct.is_finite())
                .collect();
            !gated.is_empty() && gated.iter().all(|x| x.passed)
        })
        .map(|(label, _, wall)| {
            let err = largest_error(
                rows_at(r, label)
                    .filter(|x| x.tolerance_pct.is_finite() && is_accuracy_metric(&x.metric)),
            );
            (label.clone(), err, *wall)
        });
    // The finest resolution: the smallest characteristic size when every size is known,
    // else the dearest run.
    let sizes_known = r.resolutions.iter().all(|x| x.1.is_finite() && x.1 > 0.0);
    let finest = if sizes_known {
        r.resolutions.iter().min_by(|a, b| a.1.total_cmp(&b.1))
    } else {
        by_cost.last().copied()
    };
    let dearest = finest.map(|(label, _, wall)| {
        let err = largest_error(rows_at(r, label).filter(|x| plotted.contains(&x.metric)));
        (label.clone(), err, *wall)
    });
    AccuracyCost {
        cheapest_passing,
        dearest,
    }
}

/// A seed error as printed (at most three significant digits: 1.7, 12.3, 1.82).
fn fmt_seed(e: f64) -> String {
    super::figure::tick_label(format!("{:.3}", e).parse().unwrap_or(e))
}

/// The summary table's "seed's error" cell: each seed error with what it is, or "-".
fn seed_cell(r: &BenchmarkResult) -> String {
    if r.seed_errors.is_empty() {
        return "-".to_string();
    }
    r.seed_errors
        .iter()
        .map(|e| format!("{} ({})", fmt_seed(e.error_pct), e.what))
        .collect::<Vec<_>>()
        .join("; ")
}

fn fmt_err(e: Option<f64>) -> String {
    e.map_or_else(|| "—".to_string(), |e| format!("{:.3}", e))
}

/// The accuracy-cost summary: per benchmark, the cheapest resolution that meets every bar,
/// the dearest one, the known failures with their ceilings, and a link to the section.
fn write_accuracy_cost(md: &mut String, results: &[BenchmarkResult]) {
    let _ = writeln!(
        md,
        "## Accuracy and cost at a glance\n\n\
         Per benchmark: the cheapest resolution (by wall time) at which every gated row meets its bar, \
         with the largest relative error of its gated accuracy rows and its wall time; the finest \
         resolution run (the smallest characteristic size; the dearest run when sizes are not \
         known), with the largest relative error of its accuracy rows (gated or reported; \
         `abs` metrics, in their own units, are left out of both) and its wall time; and the known \
         failures with their ceilings. The seed's error: the errors the seed itself prints for these \
         cases (per cent, or the metric's units for an `abs` metric; their sources in the section), \
         \"-\" where the seed gives none.\n"
    );
    let _ = writeln!(
        md,
        "| benchmark | seed section | seed's error | rows (failed) | cheapest resolution meeting every bar | its largest error % | its wall s | finest resolution | its largest error % | its wall s | known failures (ceilings) | total wall s |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in results {
        let failed = r.rows.iter().filter(|x| !x.passed).count();
        let total: f64 = r.resolutions.iter().map(|x| x.2).sum();
        let ac = accuracy_cost(r);
        let (c_label, c_err, c_wall) = match &ac.cheapest_passing {
            Some((l, e, w)) => (format!("`{}`", l), fmt_err(*e), format!("{:.3}", w)),
            None => ("none".to_string(), "—".to_string(), "—".to_string()),
        };
        let (d_label, d_err, d_wall) = match &ac.dearest {
            Some((l, e, w)) => (format!("`{}`", l), fmt_err(*e), format!("{:.3}", w)),
            None => ("—".to_string(), "—".to_string(), "—".to_string()),
        };
        let ceilings: Vec<f64> = crate::gate::KNOWN_FAILURES
            .iter()
            .filter(|k| k.applies_to(r.tier) && k.benchmark == r.name)
            .map(|k| k.ceiling)
            .collect();
        let known = match ceilings.len() {
            0 => "0".to_string(),
            1..=4 => format!(
                "{} (≤ {})",
                ceilings.len(),
                ceilings
                    .iter()
                    .map(|c| format!("{}", c))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            n => format!(
                "{} (ceilings {} to {})",
                n,
                ceilings.iter().copied().fold(f64::INFINITY, f64::min),
                ceilings.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            ),
        };
        let _ = writeln!(
            md,
            "| [{}](#{}) | {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} | {} | {:.1} |",
            r.name,
            r.name,
            r.seed_section,
            seed_cell(r),
            r.rows.len(),
            failed,
            c_label,
            c_err,
            c_wall,
            d_label,
            d_err,
            d_wall,
            known,
            total
        );
    }
}

/// The known failures of the gate ([`crate::gate::KNOWN_FAILURES`]) with the error each was
/// measured at, its ceiling and its value in this report.
fn write_known_failures(md: &mut String, results: &[BenchmarkResult]) {
    let tier = results.first().map_or(crate::Tier::Quick, |r| r.tier);
    let known: Vec<_> = crate::gate::KNOWN_FAILURES
        .iter()
        .filter(|k| k.applies_to(tier))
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

/// Words that mark a metric as no accuracy claim: observed orders, costs, diagnostics,
/// timings, pass/fail checks (`(1 = yes)`) and floors a value must reach (`-at-least`,
/// whose error is the shortfall). Such rows stay in the tables, never on an error axis.
/// (`wall` only as a time: a metric about a wall, such as a wall flow rate, is an accuracy.)
pub const NOT_ACCURACY: [&str; 10] = [
    "order",
    "cost",
    "diagnostic",
    "ns-per",
    "wall-time",
    "wall_time",
    "wall time",
    "wall_s",
    "(1 = yes)",
    "-at-least",
];

/// Errors below this (per cent, or the metric's units for an `abs` metric) are round-off
/// level: drawn at the floor and marked, and left out of observed orders. A panel whose
/// smallest bar is under 1000 x this floor uses a floor 1000 times below its smallest bar.
pub const ROUND_OFF_FLOOR: f64 = 1e-6;

/// Series per panel before a family is split over more panels.
pub const MAX_SERIES_PER_PANEL: usize = 6;

/// Whether a metric's rows are an accuracy claim (not an order, cost or diagnostic).
pub fn is_accuracy_metric(metric: &str) -> bool {
    let m = metric.to_ascii_lowercase();
    metric != "run-error" && !NOT_ACCURACY.iter().any(|w| m.contains(w))
}

/// Whether a metric's error is absolute (in its own units), as its name says.
fn is_abs_metric(metric: &str) -> bool {
    metric.to_ascii_lowercase().contains("abs")
}

/// The metrics on a result's error axis: accuracy metrics with at least one gated row.
pub fn plotted_metrics(r: &BenchmarkResult) -> Vec<String> {
    let mut metrics: Vec<String> = Vec::new();
    for row in &r.rows {
        if is_accuracy_metric(&row.metric)
            && row.tolerance_pct.is_finite()
            && !metrics.contains(&row.metric)
        {
            metrics.push(row.metric.clone());
        }
    }
    metrics
}

/// The family a metric is drawn with: its first word, and whether it is absolute.
fn family_of(metric: &str) -> (String, bool) {
    let word = metric
        .split(['_', '-', ' ', ':'])
        .find(|w| !w.is_empty())
        .unwrap_or(metric);
    (word.to_string(), is_abs_metric(metric))
}

/// The characteristic size of a row's resolution, if the result lists it.
fn size_of(r: &BenchmarkResult, resolution: &str) -> Option<f64> {
    r.resolutions
        .iter()
        .find(|(label, _, _)| label == resolution)
        .map(|(_, size, _)| *size)
        .filter(|s| s.is_finite() && *s > 0.0)
}

/// One case (and metric) at the resolutions it was run, sorted by run time.
struct CaseSeries<'a> {
    metric: String,
    case: String,
    rows: Vec<&'a Row>,
    order: Option<f64>,
}

/// One panel's series, its floor and its title.
struct PanelRows<'a> {
    title: String,
    /// The family's index: its panels share an error range.
    group: usize,
    abs: bool,
    series: Vec<CaseSeries<'a>>,
    floor: f64,
}

fn fmt_bar(v: f64) -> String {
    super::figure::tick_label(v)
}

/// The panels of a result's error-against-run-time figure: the rows of the plotted metrics
/// grouped per (metric, case), families split so no panel holds more than
/// [`MAX_SERIES_PER_PANEL`] series.
fn cost_panels(r: &BenchmarkResult) -> Vec<PanelRows<'_>> {
    let metrics = plotted_metrics(r);
    let mut families: Vec<((String, bool), Vec<CaseSeries>)> = Vec::new();
    for row in &r.rows {
        if !metrics.contains(&row.metric) || !row.error_pct.is_finite() || row.error_pct < 0.0 {
            continue;
        }
        let fam = family_of(&row.metric);
        let k = match families.iter().position(|(f, _)| *f == fam) {
            Some(k) => k,
            None => {
                families.push((fam, Vec::new()));
                families.len() - 1
            }
        };
        let list = &mut families[k].1;
        match list
            .iter_mut()
            .find(|s| s.metric == row.metric && s.case == row.case)
        {
            Some(s) => s.rows.push(row),
            None => list.push(CaseSeries {
                metric: row.metric.clone(),
                case: row.case.clone(),
                rows: vec![row],
                order: None,
            }),
        }
    }
    let mut panels = Vec::new();
    for (group, ((word, abs), mut series)) in families.into_iter().enumerate() {
        let min_bar = series
            .iter()
            .flat_map(|s| s.rows.iter())
            .map(|x| x.tolerance_pct)
            .filter(|t| t.is_finite() && *t > 0.0)
            .fold(f64::INFINITY, f64::min);
        let floor = ROUND_OFF_FLOOR.min(min_bar / 1000.0);
        for s in &mut series {
            s.rows.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
            let pts: Vec<(f64, f64)> = s
                .rows
                .iter()
                .filter(|x| x.error_pct > floor)
                .filter_map(|x| size_of(r, &x.resolution).map(|size| (size, x.error_pct)))
                .collect();
            s.order = observed_order(&pts);
        }
        let mut names: Vec<&str> = Vec::new();
        for s in &series {
            if !names.contains(&s.metric.as_str()) {
                names.push(&s.metric);
            }
        }
        let joined = names.join(", ");
        let base = if names.len() == 1 || joined.chars().count() <= 60 {
            joined
        } else {
            format!("{} metrics ({})", word, names.len())
        };
        // small multiples by case family: the series of one set-up (a case without its
        // option words) stay on one panel, set-ups packed in order until a panel would pass
        // MAX_SERIES_PER_PANEL; a set-up with more series than that is cut into even chunks
        let mut setups: Vec<(String, Vec<CaseSeries>)> = Vec::new();
        for s in series {
            let setup = split_option(&s.case).0.to_string();
            match setups.iter_mut().find(|(name, _)| *name == setup) {
                Some((_, list)) => list.push(s),
                None => setups.push((setup, vec![s])),
            }
        }
        let mut chunks: Vec<(Vec<String>, Vec<CaseSeries>)> = Vec::new();
        for (setup, list) in setups {
            if list.len() > MAX_SERIES_PER_PANEL {
                let count = list.len().div_ceil(MAX_SERIES_PER_PANEL);
                let per = list.len().div_ceil(count).max(1);
                let mut rest = list;
                while !rest.is_empty() {
                    let tail = rest.split_off(per.min(rest.len()));
                    chunks.push((vec![setup.clone()], rest));
                    rest = tail;
                }
                continue;
            }
            match chunks.last_mut() {
                Some((names, open)) if open.len() + list.len() <= MAX_SERIES_PER_PANEL => {
                    names.push(setup);
                    open.extend(list);
                }
                _ => chunks.push((vec![setup], list)),
            }
        }
        let count = chunks.len();
        for (k, (setups, series)) in chunks.into_iter().enumerate() {
            let title = if count > 1 {
                let named = setups.join(", ");
                if named.chars().count() <= 40 && !named.is_empty() {
                    format!("{base} · {named} ({}/{count})", k + 1)
                } else {
                    format!("{base} ({}/{count})", k + 1)
                }
            } else {
                base.clone()
            };
            panels.push(PanelRows {
                title,
                group,
                abs,
                series,
                floor,
            });
        }
    }
    panels
}

fn series_label(s: &CaseSeries, one_metric: bool) -> String {
    let mut label = if one_metric {
        s.case.clone()
    } else {
        format!("{} · {}", s.case, s.metric)
    };
    if let Some(p) = s.order {
        // `+ 0.0` turns a -0.00 (an order that rounds to zero from below) into 0.00
        let p = (p * 100.0).round() / 100.0 + 0.0;
        let _ = write!(label, "  (p = {p:.2})");
    }
    label
}

/// The gate's bars of a panel's series, one line per distinct bar (in the colour of its
/// series when only one series carries it and the panel has several bars).
fn gate_lines(series: &[CaseSeries], unit: &str) -> Vec<GateLine> {
    let mut bars: Vec<(f64, Vec<usize>)> = Vec::new();
    for (k, s) in series.iter().enumerate() {
        for x in s.rows.iter().filter(|x| x.tolerance_pct.is_finite()) {
            let t = x.tolerance_pct;
            match bars
                .iter_mut()
                .find(|(v, _)| (v - t).abs() <= 1e-9 * t.abs().max(1e-300))
            {
                Some((_, owners)) if !owners.contains(&k) => owners.push(k),
                Some(_) => {}
                None => bars.push((t, vec![k])),
            }
        }
    }
    bars.sort_by(|a, b| a.0.total_cmp(&b.0));
    let several = bars.len() > 1;
    bars.iter()
        .map(|(v, owners)| {
            let single = (owners.len() == 1).then(|| owners[0]);
            let mut label = format!("bar {}{}", fmt_bar(*v), unit);
            if let (true, Some(k)) = (several, single) {
                let _ = write!(label, " ({})", series[k].case);
            }
            GateLine {
                value: *v,
                label,
                series: single.filter(|_| several),
            }
        })
        .collect()
}

/// The seed's own errors that belong to a panel's series, as dotted lines labelled "seed"
/// (in the colour of its series when only one series carries it).
fn seed_lines(r: &BenchmarkResult, series: &[CaseSeries], unit: &str) -> Vec<GateLine> {
    let several = series.len() > 1;
    r.seed_errors
        .iter()
        .filter(|e| e.error_pct.is_finite() && e.error_pct > 0.0)
        .filter_map(|e| {
            let owners: Vec<usize> = (0..series.len())
                .filter(|&k| e.applies_to(&series[k].case, &series[k].metric))
                .collect();
            if owners.is_empty() {
                return None;
            }
            let single = (owners.len() == 1).then(|| owners[0]);
            Some(GateLine {
                value: e.error_pct,
                label: format!("seed {}{} ({})", fmt_seed(e.error_pct), unit, e.what),
                series: single.filter(|_| several),
            })
        })
        .collect()
}

fn cost_series(s: &CaseSeries, label: String) -> CostSeries {
    CostSeries {
        label,
        points: s
            .rows
            .iter()
            .map(|x| CostPoint {
                wall_s: if x.wall_s > 0.0 { x.wall_s } else { 1e-6 },
                error: x.error_pct,
                gated: x.tolerance_pct.is_finite(),
            })
            .collect(),
    }
}

/// The y label of a panel: a relative error in per cent, or an absolute error in the
/// metric's units (percentage points when every metric of the panel is a percentage).
fn y_label<'a>(abs: bool, mut metrics: impl Iterator<Item = &'a str>) -> String {
    if abs && metrics.all(|m| m.contains("pct")) {
        "|error| [percentage points]".to_string()
    } else if abs {
        "|error| [metric units]".to_string()
    } else {
        "error [%]".to_string()
    }
}

/// The error-against-run-time figure of a result, or `None` when it has no gated accuracy row.
fn cost_figure(r: &BenchmarkResult, panels: &[PanelRows]) -> Option<CostFigure> {
    if panels.is_empty() {
        return None;
    }
    let mut fig_panels = Vec::new();
    for p in panels {
        let one_metric = p.series.windows(2).all(|w| w[0].metric == w[1].metric);
        let unit = if p.abs { "" } else { " %" };
        fig_panels.push(CostPanel {
            title: p.title.clone(),
            y_label: y_label(p.abs, p.series.iter().map(|s| s.metric.as_str())),
            series: p
                .series
                .iter()
                .map(|s| cost_series(s, series_label(s, one_metric)))
                .collect(),
            bars: gate_lines(&p.series, unit),
            seeds: seed_lines(r, &p.series, unit),
            pareto: false,
            floor: p.floor,
            y_group: p.group,
        });
    }
    let plotted = plotted_metrics(r);
    let mut left_out: Vec<String> = Vec::new();
    for row in &r.rows {
        if !plotted.contains(&row.metric) && !left_out.contains(&row.metric) {
            left_out.push(row.metric.clone());
        }
    }
    let mut notes = vec![format!(
        "One line per case (and metric) at the resolutions it was run, its points in order of run time \
         (the row's wall time). Filled markers: gated rows; open markers: rows reported without a bar \
         (other resolutions of the same study). ▼: error at or below the panel's floor (round-off level \
         or zero; {} unless the legend says otherwise), drawn at the floor. Dashed: the gate's bar. \
         Dotted, labelled seed: the seed's own error for those cases (its source in REPORT.md). \
         p: observed order, the least-squares slope of log error against log resolution size \
         (three or more points above the floor).",
        fmt_bar(ROUND_OFF_FLOOR)
    )];
    if !left_out.is_empty() {
        notes.push(format!(
            "Not on an error axis (orders, costs, diagnostics, pass/fail checks, floors, or no row gated): {}.",
            left_out.join(", ")
        ));
    }
    Some(CostFigure {
        title: format!("{}: error against run time", r.name),
        x_label: "wall time of the run [s]".to_string(),
        panels: fig_panels,
        notes,
    })
}

/// Words that name an option of a scheme at the end of a case name (void-fraction schemes,
/// velocity samplings, IB forcings): cases that differ only in them are options of one set-up.
pub const OPTION_WORDS: [&str; 7] = [
    "divided",
    "smoothed",
    "kernel",
    "sampling",
    "cell",
    "linear",
    "quadratic",
];

/// A case name split into its set-up and its option: the trailing [`OPTION_WORDS`] (joined by
/// `-` or spaces) are the option; empty when the case runs the library default.
/// `model-a-difelice-divided-smoothed-sampling` -> (`model-a-difelice`, `divided-smoothed-sampling`),
/// `array c=0.125 linear` -> (`array c=0.125`, `linear`), `array c=0.125` -> (`array c=0.125`, ``).
pub fn split_option(case: &str) -> (&str, &str) {
    let mut end = case.len();
    while let Some(i) = case[..end].rfind(['-', ' ']) {
        if OPTION_WORDS.contains(&&case[i + 1..end]) {
            end = i;
        } else {
            break;
        }
    }
    (&case[..end], case[end..].trim_start_matches(['-', ' ']))
}

/// One set-up (case without its option) and metric run with several options.
struct OptionPanel<'a> {
    base: String,
    metric: String,
    abs: bool,
    /// One series per option, its rows in order of run time.
    series: Vec<CaseSeries<'a>>,
    floor: f64,
}

fn option_label(case: &str) -> &str {
    match split_option(case).1 {
        "" => "default",
        o => o,
    }
}

/// The set-ups of a result run with two or more options, per plotted metric.
fn option_panels(r: &BenchmarkResult) -> Vec<OptionPanel<'_>> {
    let metrics = plotted_metrics(r);
    let mut panels: Vec<OptionPanel> = Vec::new();
    for row in &r.rows {
        if !metrics.contains(&row.metric) || !row.error_pct.is_finite() || row.error_pct < 0.0 {
            continue;
        }
        let base = split_option(&row.case).0;
        let k = match panels
            .iter()
            .position(|p| p.base == base && p.metric == row.metric)
        {
            Some(k) => k,
            None => {
                panels.push(OptionPanel {
                    base: base.to_string(),
                    metric: row.metric.clone(),
                    abs: is_abs_metric(&row.metric),
                    series: Vec::new(),
                    floor: ROUND_OFF_FLOOR,
                });
                panels.len() - 1
            }
        };
        let p = &mut panels[k];
        match p.series.iter_mut().find(|s| s.case == row.case) {
            Some(s) => s.rows.push(row),
            None => p.series.push(CaseSeries {
                metric: row.metric.clone(),
                case: row.case.clone(),
                rows: vec![row],
                order: None,
            }),
        }
    }
    panels.retain(|p| p.series.len() >= 2);
    for p in &mut panels {
        let min_bar = p
            .series
            .iter()
            .flat_map(|s| s.rows.iter())
            .map(|x| x.tolerance_pct)
            .filter(|t| t.is_finite() && *t > 0.0)
            .fold(f64::INFINITY, f64::min);
        p.floor = ROUND_OFF_FLOOR.min(min_bar / 1000.0);
        for s in &mut p.series {
            s.rows.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
        }
    }
    panels
}

/// The rows on the Pareto front of an option panel, cheapest first.
fn option_front<'a>(p: &OptionPanel<'a>) -> Vec<&'a Row> {
    let rows: Vec<&Row> = p
        .series
        .iter()
        .flat_map(|s| s.rows.iter().copied())
        .collect();
    let pts: Vec<(f64, f64)> = rows.iter().map(|x| (x.wall_s, x.error_pct)).collect();
    pareto_front(&pts).into_iter().map(|i| rows[i]).collect()
}

/// The accuracy-cost figure of the options of one scheme, or `None` when no set-up was run
/// with several options.
fn options_figure(r: &BenchmarkResult, panels: &[OptionPanel]) -> Option<CostFigure> {
    if panels.is_empty() {
        return None;
    }
    let fig_panels = panels
        .iter()
        .enumerate()
        .map(|(group, p)| {
            let unit = if p.abs { "" } else { " %" };
            CostPanel {
                title: format!("{} · {}", p.base, p.metric),
                y_label: y_label(p.abs, std::iter::once(p.metric.as_str())),
                series: p
                    .series
                    .iter()
                    .map(|s| cost_series(s, option_label(&s.case).to_string()))
                    .collect(),
                bars: gate_lines(&p.series, unit),
                seeds: seed_lines(r, &p.series, unit),
                pareto: true,
                floor: p.floor,
                y_group: group,
            }
        })
        .collect();
    Some(CostFigure {
        title: format!("{}: options compared, error against run time", r.name),
        x_label: "wall time of the run [s]".to_string(),
        panels: fig_panels,
        notes: vec![format!(
            "One panel per set-up run with several options (the case name's trailing option words; \
             default: the case without one), every resolution of each option a point (filled: gated). \
             Ringed and joined: the Pareto front, the points no other point beats on both run time \
             and error, so the option that buys accuracy cheapest. Dashed: the gate's bars; dotted: \
             the seed's own error. ▼: at or below the floor ({} unless the legend says otherwise).",
            fmt_bar(ROUND_OFF_FLOOR)
        )],
    })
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
    if !r.seed_errors.is_empty() {
        let _ = writeln!(
            md,
            "The seed's own errors (drawn dotted on the figures):\n\n\
             | cases | metric | seed's error | what | source |\n|---|---|---|---|---|"
        );
        for e in &r.seed_errors {
            let cases = if e.case_prefix.is_empty() {
                "all".to_string()
            } else {
                format!("`{}*`", e.case_prefix)
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} |",
                cases,
                e.metric,
                fmt_seed(e.error_pct),
                e.what,
                e.source.replace('|', "/")
            );
        }
        md.push('\n');
    }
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
    // Error against run time: small multiples, one series per case and metric.
    let panels = cost_panels(r);
    match cost_figure(r, &panels) {
        Some(fig) => {
            let _ = writeln!(
                md,
                "Error against run time, per case (points in order of run time; p: observed order):\n"
            );
            let _ = writeln!(
                md,
                "| panel | case | metric | resolutions | cheapest: error, wall s | dearest: error, wall s | p |\n\
                 |---|---|---|---|---|---|---|"
            );
            for p in &panels {
                for s in &p.series {
                    let (Some(first), Some(last)) = (s.rows.first(), s.rows.last()) else {
                        continue;
                    };
                    let labels: Vec<&str> = s.rows.iter().map(|x| x.resolution.as_str()).collect();
                    let _ = writeln!(
                        md,
                        "| {} | {} | {} | {} | {:.4}, {:.3} | {:.4}, {:.3} | {} |",
                        p.title,
                        s.case,
                        s.metric,
                        labels.join(", "),
                        first.error_pct,
                        first.wall_s,
                        last.error_pct,
                        last.wall_s,
                        s.order
                            .map_or_else(|| "—".to_string(), |o| format!("{:.2}", o))
                    );
                }
            }
            md.push('\n');
            let file = format!("{}-error-vs-runtime.svg", r.name);
            let svg = render_cost_svg(&fig).map_err(|e| io_err(&out.join(&file), e))?;
            let path = out.join(&file);
            fs::write(&path, svg).map_err(|e| io_err(&path, e))?;
            let _ = writeln!(md, "![error against run time]({})\n", file);
        }
        None => {
            let _ = writeln!(
                md,
                "No gated accuracy row, so no error-against-run-time figure.\n"
            );
        }
    }
    let options = option_panels(r);
    if let Some(fig) = options_figure(r, &options) {
        let _ = writeln!(
            md,
            "Options of one scheme compared: the Pareto front (points no other point beats on both \
             run time and error), cheapest first:\n"
        );
        let _ = writeln!(
            md,
            "| set-up | metric | options | front: option @ resolution (wall s, error) |\n|---|---|---|---|"
        );
        for p in &options {
            let names: Vec<&str> = p.series.iter().map(|s| option_label(&s.case)).collect();
            let front: Vec<String> = option_front(p)
                .iter()
                .map(|x| {
                    format!(
                        "{} @ {} ({:.3}, {:.4})",
                        option_label(&x.case),
                        x.resolution,
                        x.wall_s,
                        x.error_pct
                    )
                })
                .collect();
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} |",
                p.base,
                p.metric,
                names.join(", "),
                front.join("; ")
            );
        }
        md.push('\n');
        let file = format!("{}-options-error-vs-runtime.svg", r.name);
        let svg = render_cost_svg(&fig).map_err(|e| io_err(&out.join(&file), e))?;
        let path = out.join(&file);
        fs::write(&path, svg).map_err(|e| io_err(&path, e))?;
        let _ = writeln!(
            md,
            "![options compared: error against run time]({})\n",
            file
        );
    }
    if !r.stage_seconds.is_empty() {
        let _ = writeln!(md, "| stage | wall s |\n|---|---|");
        for (s, t) in &r.stage_seconds {
            let _ = writeln!(md, "| {} | {:.3} |", s, t);
        }
        md.push('\n');
    }
    Ok(())
}

fn parse_num(text: &str) -> f64 {
    match text.trim() {
        "inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        t => t.parse().unwrap_or(f64::NAN),
    }
}

/// Results rebuilt from a `summary.csv` alone (rows and, per resolution, the largest row wall
/// time; sizes, figures and texts are not in the CSV, so observed orders cannot be computed;
/// the seed's section and errors of a registered benchmark are taken from it).
/// Lets the report's tables and error-against-run-time figures be redrawn from a committed
/// summary.
pub fn results_from_summary(path: &Path, tier: crate::Tier) -> Result<Vec<BenchmarkResult>> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| io_err(path, e))?;
    let header = reader.headers().map_err(|e| io_err(path, e))?.clone();
    if header.iter().collect::<Vec<_>>().join(",") != SUMMARY_HEADER {
        return Err(Error::invalid(
            "summary.csv header",
            header.iter().collect::<Vec<_>>().join(","),
            SUMMARY_HEADER,
        ));
    }
    let mut results: Vec<BenchmarkResult> = Vec::new();
    for record in reader.records() {
        let rec = record.map_err(|e| io_err(path, e))?;
        let field = |k: usize| rec.get(k).unwrap_or("").to_string();
        let row = Row {
            benchmark: field(0),
            case: field(1),
            resolution: field(2),
            metric: field(3),
            value: parse_num(&field(4)),
            reference: parse_num(&field(5)),
            error_pct: parse_num(&field(6)),
            tolerance_pct: parse_num(&field(7)),
            wall_s: parse_num(&field(8)),
            passed: field(9) == "true",
        };
        let k = match results.iter().position(|r| r.name == row.benchmark) {
            Some(k) => k,
            None => {
                results.push(BenchmarkResult::empty(&row.benchmark, tier));
                results.len() - 1
            }
        };
        let r = &mut results[k];
        let wall = if row.wall_s.is_finite() {
            row.wall_s
        } else {
            0.0
        };
        match r.resolutions.iter_mut().find(|x| x.0 == row.resolution) {
            Some(x) => x.2 = x.2.max(wall),
            None => r.resolutions.push((row.resolution.clone(), f64::NAN, wall)),
        }
        r.rows.push(row);
    }
    // The seed's section and errors are constants of each benchmark, not in the CSV: take
    // them from it.
    let registry = benchmarks::all();
    for r in &mut results {
        if let Some(b) = registry.iter().find(|b| b.name() == r.name) {
            r.seed_section = b.seed_section().to_string();
            r.seed_errors = b.seed_errors();
        }
    }
    Ok(results)
}

/// Make sure nothing unexpected happens to rows of a result (used by tests).
pub fn failed_rows(r: &BenchmarkResult) -> Vec<&Row> {
    r.rows.iter().filter(|x| !x.passed).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_costs_and_diagnostics_are_no_accuracy() {
        for m in [
            "poiseuille_l2_observed_order",
            "cost: coupled-ns-per-particle-step",
            "diagnostic: relative-std-abs",
            "wall_time_per_step",
            "run-error",
            "refused-naming-time.cfl (1 = yes)",
            "relative-std-pct-at-least",
        ] {
            assert!(!is_accuracy_metric(m), "{m}");
        }
        for m in [
            "K",
            "poiseuille_masked_over_boundary_wall_flow_rate",
            "restitution-abs",
            "vw/vt",
        ] {
            assert!(is_accuracy_metric(m), "{m}");
        }
    }

    #[test]
    fn families_are_the_first_word_and_the_unit() {
        assert_eq!(
            family_of("drag-ratio-dallavalle"),
            ("drag".to_string(), false)
        );
        assert_eq!(
            family_of("restitution-abs"),
            ("restitution".to_string(), true)
        );
        assert_eq!(
            family_of("psd D_prof mean of rows+columns"),
            ("psd".to_string(), false)
        );
        assert_eq!(family_of("vw/vt"), ("vw/vt".to_string(), false));
    }

    #[test]
    fn options_are_the_trailing_option_words() {
        assert_eq!(
            split_option("model-a-difelice-divided-smoothed-sampling"),
            ("model-a-difelice", "divided-smoothed-sampling")
        );
        assert_eq!(
            split_option("model-b-kochhill-divided"),
            ("model-b-kochhill", "divided")
        );
        assert_eq!(
            split_option("array c=0.125 linear"),
            ("array c=0.125", "linear")
        );
        assert_eq!(split_option("array c=0.125"), ("array c=0.125", ""));
        assert_eq!(split_option("pp e=0.5 u=1"), ("pp e=0.5 u=1", ""));
        assert_eq!(split_option("linear"), ("linear", ""));
    }

    #[test]
    fn observed_order_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [0.1, 0.05, 0.025]
            .iter()
            .map(|h: &f64| (*h, 3.0 * h * h))
            .collect();
        assert!((observed_order(&pts).unwrap() - 2.0).abs() < 1e-12);
        assert!(observed_order(&pts[..2]).is_none());
    }
}
