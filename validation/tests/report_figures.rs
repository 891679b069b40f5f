//! The figures the report writes, checked as a reader's tools would read them: every SVG is
//! well-formed XML, every panel has at least three numeric tick labels on each axis, every
//! plotted point lies inside its panel's plotting area, and the error-against-run-time
//! figure joins each series' points in order of run time. Checked on a synthetic result
//! (several cases and resolutions, a round-off value, ranges under a decade, more series
//! than one panel holds) and on the committed quick report's rows (`reports/quick/summary.csv`),
//! plus the stored per-benchmark results when a local run left them.

use proppant_validation::figure::{Figure, Heatmap, Series, SeriesStyle, DATA_GROUP_CLASS};
use proppant_validation::{report, BenchmarkResult, Row, Tier};
use std::fs;
use std::path::{Path, PathBuf};

/// A plotting area in pixels: x0, y0, x1, y1.
type Area = (f64, f64, f64, f64);

fn nums(text: &str) -> Vec<f64> {
    text.split([' ', ','])
        .filter(|t| !t.is_empty())
        .map(|t| t.parse::<f64>().expect("a number"))
        .collect()
}

fn attr(node: roxmltree::Node, name: &str) -> f64 {
    node.attribute(name)
        .unwrap_or_else(|| panic!("<{}> without {}", node.tag_name().name(), name))
        .parse()
        .expect("a numeric attribute")
}

fn inside(area: Area, (x, y): (f64, f64)) -> bool {
    let tol = 1.5;
    x >= area.0 - tol && x <= area.2 + tol && y >= area.1 - tol && y <= area.3 + tol
}

/// The numeric text elements of the document: (x, y, value).
fn numeric_texts(doc: &roxmltree::Document) -> Vec<(f64, f64, f64)> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| {
            let v: f64 = n.text()?.trim().parse().ok()?;
            Some((attr(n, "x"), attr(n, "y"), v))
        })
        .collect()
}

/// Check one SVG; returns the number of panels. `cost` also checks that each series'
/// line runs in order of run time (x never decreases along a polyline).
fn check_svg(name: &str, svg: &str, cost: bool) -> usize {
    let doc = roxmltree::Document::parse(svg)
        .unwrap_or_else(|e| panic!("{name} is not well-formed XML: {e}"));
    let texts = numeric_texts(&doc);
    let groups: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some(DATA_GROUP_CLASS))
        .collect();
    assert!(!groups.is_empty(), "{name}: no plotting area");
    for g in &groups {
        let a = nums(g.attribute("data-area").expect("data-area"));
        let area: Area = (a[0], a[1], a[2], a[3]);
        assert!(
            area.2 > area.0 + 50.0 && area.3 > area.1 + 50.0,
            "{name}: area {area:?}"
        );
        let mut plotted = 0;
        for n in g.descendants().filter(|n| n.is_element() && *n != *g) {
            let points: Vec<(f64, f64)> = match n.tag_name().name() {
                "circle" => vec![(attr(n, "cx"), attr(n, "cy"))],
                "polygon" => {
                    // A marker: its centre.
                    let v = nums(n.attribute("points").unwrap_or(""));
                    let k = (v.len() / 2) as f64;
                    let cx = v.iter().step_by(2).sum::<f64>() / k;
                    let cy = v.iter().skip(1).step_by(2).sum::<f64>() / k;
                    vec![(cx, cy)]
                }
                "polyline" => {
                    let v = nums(n.attribute("points").unwrap_or(""));
                    let pts: Vec<(f64, f64)> = v.chunks(2).map(|c| (c[0], c[1])).collect();
                    // Closed outlines are open markers: check their centre.
                    if pts.len() > 3 && pts.first() == pts.last() {
                        let k = (pts.len() - 1) as f64;
                        let cx = pts[..pts.len() - 1].iter().map(|p| p.0).sum::<f64>() / k;
                        let cy = pts[..pts.len() - 1].iter().map(|p| p.1).sum::<f64>() / k;
                        vec![(cx, cy)]
                    } else {
                        if cost {
                            assert!(
                                pts.windows(2).all(|w| w[1].0 >= w[0].0),
                                "{name}: a line not in order of run time: {pts:?}"
                            );
                        }
                        pts
                    }
                }
                "line" => vec![
                    (attr(n, "x1"), attr(n, "y1")),
                    (attr(n, "x2"), attr(n, "y2")),
                ],
                "rect" => {
                    let (x, y) = (attr(n, "x"), attr(n, "y"));
                    let (w, h) = (attr(n, "width"), attr(n, "height"));
                    vec![(x, y), (x + w, y + h)]
                }
                other => panic!("{name}: unexpected <{other}> among the plotted points"),
            };
            for p in points {
                assert!(
                    inside(area, p),
                    "{name}: <{}> at {p:?} outside its plotting area {area:?}",
                    n.tag_name().name()
                );
            }
            plotted += 1;
        }
        assert!(plotted > 0, "{name}: a panel with nothing plotted");
        let mut x_ticks: Vec<f64> = texts
            .iter()
            .filter(|(x, y, _)| {
                *y > area.3 && *y <= area.3 + 35.0 && *x >= area.0 - 30.0 && *x <= area.2 + 30.0
            })
            .map(|t| t.2)
            .collect();
        let mut y_ticks: Vec<f64> = texts
            .iter()
            .filter(|(x, y, _)| {
                *x < area.0 && *x >= area.0 - 75.0 && *y >= area.1 - 12.0 && *y <= area.3 + 12.0
            })
            .map(|t| t.2)
            .collect();
        for ticks in [&mut x_ticks, &mut y_ticks] {
            ticks.sort_by(f64::total_cmp);
            ticks.dedup();
        }
        assert!(
            x_ticks.len() >= 3,
            "{name}: panel {area:?} has x tick labels {x_ticks:?}"
        );
        assert!(
            y_ticks.len() >= 3,
            "{name}: panel {area:?} has y tick labels {y_ticks:?}"
        );
    }
    groups.len()
}

/// Check every SVG in `dir`; returns (file, panels) pairs.
fn check_dir(dir: &Path) -> Vec<(String, usize)> {
    let mut checked = Vec::new();
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .expect("read the report folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let svg = fs::read_to_string(&path).expect("read an SVG");
        let panels = check_svg(&name, &svg, name.ends_with("-error-vs-runtime.svg"));
        checked.push((name, panels));
    }
    checked
}

/// Remove a scratch folder unless `PROPPANT_KEEP_FIGURES` is set (to look at the figures).
fn done(dir: &Path) {
    if std::env::var_os("PROPPANT_KEEP_FIGURES").is_none() {
        let _ = fs::remove_dir_all(dir);
    } else {
        eprintln!("figures kept in {}", dir.display());
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "proppant-report-figures-{}-{name}",
        std::process::id()
    ));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

fn row(case: &str, res: &str, metric: &str, error: f64, tol: f64, wall: f64) -> Row {
    Row {
        benchmark: "synthetic".into(),
        case: case.into(),
        resolution: res.into(),
        metric: metric.into(),
        value: 1.0 + error / 100.0,
        reference: 1.0,
        error_pct: error,
        tolerance_pct: tol,
        wall_s: wall,
        passed: error.is_finite() && error <= tol,
    }
}

/// Eight cases over three resolutions (listed dearest first, so run order is not cost
/// order), errors and times each within a decade, an exact zero and round-off errors on an
/// absolute metric, two bars on one metric, and rows that must stay off the error axis.
fn synthetic() -> BenchmarkResult {
    let resolutions = [
        ("32", 1.0 / 32.0, 0.31),
        ("16", 1.0 / 16.0, 0.12),
        ("24", 1.0 / 24.0, 0.2),
    ];
    let mut rows = Vec::new();
    for (label, size, wall) in resolutions {
        for k in 0..8 {
            let case = format!("case-{k}");
            // Second order in the size, errors between 0.39 and 2.7 % (under a decade).
            let e = (1.0 + 0.1 * k as f64) * 400.0 * size * size;
            let tol = if label == "32" { 2.5 } else { f64::INFINITY };
            rows.push(row(
                &case,
                label,
                "speed",
                e,
                tol,
                wall * (1.0 + 0.01 * k as f64),
            ));
        }
        let round_off = match label {
            "16" => 0.0,
            "24" => 1e-12,
            _ => 3e-11,
        };
        rows.push(row(
            "walls",
            label,
            "divergence_max_abs",
            round_off,
            1e-8,
            wall,
        ));
        // A metric about a wall is an accuracy; a wall time is not.
        rows.push(row(
            "channel",
            label,
            "masked_wall_flow_rate",
            0.1 / size,
            5.0,
            wall,
        ));
        rows.push(row("all", label, "wall_time_per_step", 3.0, 5.0, wall));
        let drag = if label == "16" {
            6.0
        } else {
            4.0 - 50.0 * size
        };
        rows.push(row("lead", label, "drag-lead", drag, 5.0, wall));
        rows.push(row("trail", label, "drag-trail", drag * 0.5, 3.0, wall));
        rows.push(row("all", label, "speed_observed_order", 1.5, 10.0, wall));
        rows.push(row(
            "all",
            label,
            "cost: ns-per-step",
            100.0,
            f64::INFINITY,
            wall,
        ));
    }
    let narrow = Figure::new(
        "narrow",
        "K against x/d (a range under a decade)",
        "x/d",
        "K",
    )
    .log_log()
    .with_series(Series::new(
        "array c=0.125",
        vec![(0.0833, 4.31), (0.1, 4.35), (0.125, 4.32)],
        SeriesStyle::LineMarkers,
    ))
    .with_series(Series::new(
        "reference",
        vec![(0.0833, 4.292), (0.125, 4.292)],
        SeriesStyle::Dashed,
    ))
    .with_series(
        Series::new(
            "measured",
            vec![(0.09, 4.30), (0.11, 4.33)],
            SeriesStyle::Markers,
        )
        .with_errors(vec![(0.01, 0.02), (0.015, 0.01)]),
    );
    let linear =
        Figure::new("linear", "a linear figure", "t [s]", "gap [m]").with_series(Series::new(
            "gap",
            (0..50)
                .map(|i| (i as f64 * 1e-4, 1e-6 * (i as f64 * 0.3).sin()))
                .collect(),
            SeriesStyle::Line,
        ));
    let mut map = Figure::new("map", "height map", "x [m]", "y [m]");
    map.heatmap = Some(Heatmap {
        nx: 4,
        ny: 3,
        values: (0..12).map(|i| i as f64).collect(),
        extent: (2e-3, 1.5e-3),
    });
    BenchmarkResult {
        name: "synthetic".into(),
        seed_section: "none".into(),
        description: "a synthetic result for the figure checks".into(),
        references: Vec::new(),
        tier: Tier::Quick,
        rows,
        resolutions: resolutions
            .iter()
            .map(|(l, s, w)| (l.to_string(), *s, *w))
            .collect(),
        figures: vec![narrow, linear, map],
        notes: Vec::new(),
        stage_seconds: Vec::new(),
        errors: Vec::new(),
        commit: String::new(),
        seed_errors: Vec::new(),
    }
}

#[test]
fn synthetic_report_figures_read_at_a_glance() {
    let out = scratch("synthetic");
    let result = synthetic();
    assert_eq!(
        report::plotted_metrics(&result),
        [
            "speed",
            "divergence_max_abs",
            "masked_wall_flow_rate",
            "drag-lead",
            "drag-trail"
        ]
    );
    report::write_report(&out, &[result]).expect("write the report");
    let checked = check_dir(&out);
    assert_eq!(checked.len(), 4, "{checked:?}");
    let cost = checked
        .iter()
        .find(|(n, _)| n == "synthetic-error-vs-runtime.svg")
        .expect("the error-against-run-time figure");
    // speed: 8 series over two panels; divergence; masked; drag-lead + drag-trail share a
    // family.
    assert_eq!(cost.1, 5, "{checked:?}");
    let svg = fs::read_to_string(out.join("synthetic-error-vs-runtime.svg")).unwrap();
    // the two panels of one metric family, titled with the set-ups they hold when short
    assert!(
        svg.contains("speed") && svg.contains("(1/2)") && svg.contains("(2/2)"),
        "two speed panels"
    );
    assert!(svg.contains(
        "or no row gated): wall_time_per_step, speed_observed_order, cost: ns-per-step."
    ));
    assert!(!svg.contains("speed_observed_order ·") && !svg.contains("ns-per-step ·"));
    // The round-off values are drawn at the floor, 1000 x below the 1e-8 bar, and say so.
    assert!(svg.contains("at or below 1.0e-11"), "no floor legend");
    // Second order in the resolution size, printed in the legend.
    assert!(
        svg.contains("(p = 2.00)"),
        "no observed order in the legend"
    );
    // Two bars on the drag family, each labelled with its case.
    assert!(svg.contains("bar 3 % (trail)") && svg.contains("bar 5 % (lead)"));
    let md = fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(md.contains("## Accuracy and cost at a glance"));
    // At 16 the drag-lead row (6 %) misses its 5 % bar: the cheapest passing resolution is 24.
    let line = md
        .lines()
        .find(|l| l.starts_with("| [synthetic](#synthetic)"))
        .expect("the summary row");
    assert!(
        line.contains("| `24` |") && line.contains("| `32` |"),
        "{line}"
    );
    done(&out);
}

/// The checks above can fail: a point moved out of its panel, a panel whose y labels are
/// gone, a line joined against run order, and broken XML are each caught.
#[test]
fn the_figure_check_catches_bad_figures() {
    let out = scratch("bad");
    report::write_report(&out, &[synthetic()]).expect("write the report");
    let good = fs::read_to_string(out.join("synthetic-error-vs-runtime.svg")).unwrap();
    check_svg("good", &good, true);
    let fails = |svg: String| std::panic::catch_unwind(|| check_svg("bad", &svg, true)).is_err();
    // A circle far outside every plotting area, inside the first data group.
    let open = good.find("<g class=\"plot-data\"").unwrap();
    let after = open + good[open..].find('>').unwrap() + 1;
    let mut moved = good.clone();
    moved.insert_str(after, "<circle cx=\"-50\" cy=\"-50\" r=\"3\"/>");
    assert!(fails(moved), "a point outside its panel was not caught");
    // Every tick label made non-numeric.
    let unlabelled = good
        .replace("\n0.", "\nx0.")
        .replace("\n1", "\nx1")
        .replace("\n2", "\nx2")
        .replace("\n3", "\nx3")
        .replace("\n5", "\nx5");
    assert!(fails(unlabelled), "missing tick labels were not caught");
    // A line whose points run backwards in time.
    let start = after + good[after..].find("<polyline").unwrap();
    let key = "points=\"";
    let p0 = start + good[start..].find(key).unwrap() + key.len();
    let p1 = p0 + good[p0..].find('"').unwrap();
    let reversed: Vec<&str> = good[p0..p1].split_whitespace().rev().collect();
    let mut backwards = good.clone();
    backwards.replace_range(p0..p1, &reversed.join(" "));
    assert!(fails(backwards), "a line against run order was not caught");
    assert!(
        fails(good.replacen("</g>", "", 1)),
        "broken XML was not caught"
    );
    done(&out);
}

#[test]
fn committed_quick_report_figures_read_at_a_glance() {
    let root = proppant_validation::repository_root();
    let quick = root.join("reports").join("quick");
    let summary = quick.join("summary.csv");
    let results = report::results_from_summary(&summary, Tier::Quick).expect("read summary.csv");
    assert!(
        results.len() >= 5,
        "summary.csv holds {} benchmarks",
        results.len()
    );
    let out = scratch("quick-summary");
    report::write_report(&out, &results).expect("write the report from summary.csv");
    let checked = check_dir(&out);
    assert!(
        checked.len() >= results.len() - 1,
        "figures written: {checked:?}"
    );
    // Options of one scheme compared where a benchmark runs several: terminal-velocity's
    // schemes and samplings, the IB forcings.
    for name in ["terminal-velocity", "ib-drag-verification", "wall-settling"] {
        let file = format!("{name}-options-error-vs-runtime.svg");
        assert!(
            checked.iter().any(|(n, panels)| *n == file && *panels >= 2),
            "no {file}: {checked:?}"
        );
    }
    // The seed's own errors on the error-against-run-time figures, and in the summary table.
    let tv = fs::read_to_string(out.join("terminal-velocity-error-vs-runtime.svg")).unwrap();
    for seed in ["seed 1.7 %", "seed 1.3 %", "seed 1.8 %", "seed 12.3 %"] {
        assert!(tv.contains(seed), "no {seed} line on terminal-velocity");
    }
    let fs_svg = fs::read_to_string(out.join("fractal-surface-error-vs-runtime.svg")).unwrap();
    assert!(fs_svg.contains("seed 2.4 %") && fs_svg.contains("seed 0.667 %"));
    let md = fs::read_to_string(out.join("REPORT.md")).unwrap();
    let header = md
        .lines()
        .find(|l| l.starts_with("| benchmark | seed section | seed's error |"))
        .expect("the accuracy-cost summary with a seed's error column");
    let cells = header.matches('|').count();
    for r in &results {
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("| [{}](#{})", r.name, r.name)))
            .unwrap_or_else(|| panic!("no summary row for {}", r.name));
        assert_eq!(line.matches('|').count(), cells, "{line}");
        let seed_cell = line.split('|').nth(3).unwrap().trim();
        match r.name.as_str() {
            "terminal-velocity" => assert!(seed_cell.starts_with("1.7 (Model A"), "{line}"),
            "sludge-line" => assert!(seed_cell.contains("11.4") && seed_cell.contains("13.4")),
            "dem-contact" => assert_eq!(seed_cell, "-"),
            _ => {}
        }
    }
    // The stored results of a local quick run, with the benchmarks' own figures, if present.
    done(&out);
    let stored = report::load_results(&quick).expect("load stored results");
    if !stored.is_empty() {
        let out = scratch("quick-stored");
        report::write_report(&out, &stored).expect("write the report from stored results");
        check_dir(&out);
        done(&out);
    }
}

/// Options of one scheme on one figure: the Pareto front is ringed and listed, the seed's
/// error drawn dotted and labelled, and a stored result without seed errors still loads.
#[test]
fn options_figure_marks_the_pareto_front_and_the_seed() {
    let out = scratch("options");
    let mut rows = Vec::new();
    // (case, wall, error) at three resolutions: `linear` is cheap and coarse, the default
    // dearer and more accurate, `quadratic` beaten by the default everywhere.
    for (res, f) in [("a", 1.0), ("b", 2.0), ("c", 4.0)] {
        rows.push(row("set", res, "speed", 8.0 / f, 5.0, 0.1 * f));
        rows.push(row("set linear", res, "speed", 16.0 / f, 5.0, 0.05 * f));
        rows.push(row("set quadratic", res, "speed", 20.0 / f, 5.0, 0.3 * f));
    }
    let mut result = BenchmarkResult {
        rows,
        resolutions: ["a", "b", "c"]
            .iter()
            .map(|l| (l.to_string(), f64::NAN, 0.0))
            .collect(),
        ..BenchmarkResult::empty("synthetic", Tier::Quick)
    };
    result.seed_errors = vec![proppant_validation::SeedError::new(
        "set",
        "speed",
        "a printed mean",
        3.5,
        "a printed number",
    )];
    // The front: linear at 0.05 s (16 %), 0.1 s (8 %), 0.2 s (4 %); default at 0.1 s and 0.2 s
    // (the same cost and error as linear's: neither beats the other on both) and 0.4 s (2 %).
    // Quadratic never: default is cheaper and more accurate at each of its points.
    let pts: Vec<(f64, f64)> = result
        .rows
        .iter()
        .map(|x| (x.wall_s, x.error_pct))
        .collect();
    let front = proppant_validation::figure::pareto_front(&pts);
    assert!(front
        .iter()
        .all(|&i| !result.rows[i].case.ends_with("quadratic")));
    assert_eq!(front.len(), 6, "{front:?}");
    report::write_report(&out, &[result]).expect("write the report");
    let checked = check_dir(&out);
    assert!(checked
        .iter()
        .any(|(n, p)| n == "synthetic-options-error-vs-runtime.svg" && *p == 1));
    let svg = fs::read_to_string(out.join("synthetic-options-error-vs-runtime.svg")).unwrap();
    assert!(svg.contains("Pareto front") && svg.contains("seed 3.5 % (a printed mean)"));
    // One ring (an open black circle of radius 8) per front point.
    assert_eq!(svg.matches(r#"r="8""#).count(), front.len(), "rings");
    let md = fs::read_to_string(out.join("REPORT.md")).unwrap();
    let line = md
        .lines()
        .find(|l| l.starts_with("| set | speed |"))
        .expect("the front table");
    assert!(line.contains("default, linear, quadratic"), "{line}");
    assert!(line.contains("linear @ a (0.050, 16.0000)") && !line.contains("quadratic @"));
    assert!(md.contains("| `set*` | speed | 3.5 | a printed mean | a printed number |"));
    // A result stored before the seed errors existed still loads.
    let json = serde_json::to_value(BenchmarkResult::empty("x", Tier::Quick)).unwrap();
    let mut old = json.as_object().unwrap().clone();
    old.remove("seed_errors");
    let back: BenchmarkResult = serde_json::from_value(old.into()).expect("old result loads");
    assert!(back.seed_errors.is_empty());
    done(&out);
}
