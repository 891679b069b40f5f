//! The CI gate: the quick tier of every benchmark, each as its own test. Each
//! test stores its result and rebuilds `reports/quick/` from all stored results
//! (in registry order), so the report comes out whole however tests interleave.

use proppant_validation::{benchmarks, report, runner, Tier};

/// Rows known not to meet their bar yet, as (benchmark, case, resolution, metric).
/// They stay `passed=false` in `summary.csv` and REPORT.md; the gate accepts them
/// only while they still fail (strict: a listed row that starts passing fails the
/// gate until it is removed here), and every other row must pass. Each entry says
/// why; the measured numbers are in the report.
const KNOWN_FAILURES: &[(&str, &str, &str, &str)] = &[
    // Sludge line, quick (C = 10 %, 5 x 5 x 8.3 mm, rate fitted after the line has left
    // its top fluid cell): 10.7 % (A, bar 8 %) and 13.0 % (B, bar 10 %) slower than
    // Richardson-Zaki; the seed's own errors are 11.4 % / 13.4 % (issue 6).
    (
        "sludge-line",
        "model-a-mean-C=10",
        "x/d=3.33",
        "mean-error-pct-abs",
    ),
    (
        "sludge-line",
        "model-b-mean-C=10",
        "x/d=3.33",
        "mean-error-pct-abs",
    ),
    // IB drag at solid fraction 0.216, 10 cells/d, with the linear forcing option: 8.7 %
    // high (bar 3 %); the linear forcing is 1-13 % high at 8-12 cells/d depending on where
    // the surface cuts the grid (issue 7). The default quadratic forcing passes it (-1.8 %).
    (
        "ib-drag-verification",
        "array c=0.216 linear",
        "x/d=0.1",
        "K",
    ),
    // Wall settling, Stokes limit, d/a = 0.4 at 8.8 cells/d, with the linear forcing option:
    // v_w/v_t 3.4 % below Faxen (bar 3 %). Box (0.1 %) and convergence (0.03 %) are measured
    // small; the linear-forcing sphere drags 0-3.5 % too much at 8-10 cells/d depending on
    // the resolution and on where the centre sits within a cell (8 and 9.6 cells/d pass at
    // +0.4 % and -2.0 %; issue 7). The default quadratic forcing passes it (-1.5 %).
    (
        "wall-settling",
        "stokes d/a=0.4 linear",
        "x/d=0.1136",
        "vw/vt",
    ),
];

fn is_known_failure(r: &proppant_validation::Row) -> bool {
    KNOWN_FAILURES
        .iter()
        .any(|k| k.0 == r.benchmark && k.1 == r.case && k.2 == r.resolution && k.3 == r.metric)
}

fn gate(name: &str) {
    let bench =
        benchmarks::by_name(name).unwrap_or_else(|| panic!("benchmark {name} is not registered"));
    let result = runner::run_benchmark(bench.as_ref(), Tier::Quick);
    let out = proppant_validation::repository_root()
        .join("reports")
        .join("quick");
    report::record_and_rebuild(&result, &out).expect("write the quick report");
    assert!(!result.rows.is_empty(), "{name}: produced no rows");
    let unexpected: Vec<_> = report::failed_rows(&result)
        .into_iter()
        .filter(|r| !is_known_failure(r))
        .collect();
    assert!(
        unexpected.is_empty() && result.errors.is_empty(),
        "{name}: {} failed rows, errors {:?}:\n{}",
        unexpected.len(),
        result.errors,
        unexpected
            .iter()
            .map(|r| format!(
                "  {} {} {} value={} reference={} error_pct={} tol={}",
                r.case, r.resolution, r.metric, r.value, r.reference, r.error_pct, r.tolerance_pct
            ))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let now_passing: Vec<_> = result
        .rows
        .iter()
        .filter(|r| r.passed && is_known_failure(r))
        .map(|r| format!("{} {} {} {}", r.benchmark, r.case, r.resolution, r.metric))
        .collect();
    assert!(
        now_passing.is_empty(),
        "{name}: rows listed in KNOWN_FAILURES now pass; remove them from the list: {now_passing:?}"
    );
    for k in KNOWN_FAILURES.iter().filter(|k| k.0 == name) {
        assert!(
            result
                .rows
                .iter()
                .any(|r| r.case == k.1 && r.resolution == k.2 && r.metric == k.3),
            "{name}: KNOWN_FAILURES entry {k:?} matches no row"
        );
    }
}

/// Every registered benchmark must have its gate below (this test fails if one is missing).
#[test]
fn every_benchmark_is_gated() {
    let gated: &[&str] = GATED;
    for b in benchmarks::all() {
        assert!(
            gated.contains(&b.name()),
            "benchmark {} has no quick-tier gate in tests/vv_quick.rs",
            b.name()
        );
    }
}

macro_rules! gates {
    ($($fn_name:ident => $bench:literal),* $(,)?) => {
        const GATED: &[&str] = &[$($bench),*];
        $(
            #[test]
            fn $fn_name() {
                gate($bench);
            }
        )*
    };
}

gates! {
    fractal_profile => "fractal-profile",
    dem_contact => "dem-contact",
    fractal_surface => "fractal-surface",
    fluid_verification => "fluid-verification",
    unresolved_rebound => "unresolved-rebound",
    terminal_velocity => "terminal-velocity",
    ib_drag_verification => "ib-drag-verification",
    wake_drag => "wake-drag",
    wall_settling => "wall-settling",
    sludge_line => "sludge-line",
}
