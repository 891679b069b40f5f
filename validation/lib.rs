//! The V&V suite: one benchmark per chapter-4 case of the seed, a runner that
//! times each resolution, and a report writer (`summary.csv`, `REPORT.md`, SVG).
//!
//! This crate sits beside the library: it uses `proppant` as any user would, and the
//! library knows nothing of benchmarks, reports or plots. A benchmark implements
//! [`Benchmark`]; it is listed once in [`benchmarks::all`]. The `proppant-vv` binary
//! (and `proppant vv`, which hands over to it) runs a tier and writes the report.

pub mod benchmarks;
pub mod figure;
pub mod gate;
pub mod report;
pub mod runner;
pub mod setups;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use figure::{Figure, Series, SeriesStyle};

/// The repository's root (the library's folder), where `reference-data/` and `reports/` live.
pub fn repository_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// How much to run: `Quick` is what CI runs (minutes on 2 cores), `Full` the
/// seed's own resolutions (may take hours).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tier {
    Quick,
    Full,
}

impl Tier {
    pub fn as_str(self) -> &'static str {
        match self {
            Tier::Quick => "quick",
            Tier::Full => "full",
        }
    }
}

impl std::str::FromStr for Tier {
    type Err = proppant::Error;
    fn from_str(s: &str) -> proppant::Result<Self> {
        match s {
            "quick" => Ok(Tier::Quick),
            "full" => Ok(Tier::Full),
            other => Err(proppant::Error::invalid("tier", other, "quick or full")),
        }
    }
}

/// A published (or computed) reference a benchmark compares against.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Reference {
    /// Short name, e.g. "Richardson & Zaki (1954) eq 2.1".
    pub name: String,
    /// Exact source: paper, table, or `reference-data/<file>` with its kind
    /// (printed / digitised by others / computed).
    pub source: String,
}

impl Reference {
    pub fn new(name: &str, source: &str) -> Self {
        Self {
            name: name.to_string(),
            source: source.to_string(),
        }
    }
}

/// One resolution (mesh, time step, profile length ...) a benchmark runs at.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Resolution {
    /// The `resolution` column, e.g. `512`, `x/d=3.33`, `dt=1e-7`.
    pub label: String,
    /// A characteristic size that shrinks as the resolution is refined
    /// (cell size, dt, 1/points), used for the observed convergence order.
    pub size: f64,
}

impl Resolution {
    pub fn new(label: impl Into<String>, size: f64) -> Self {
        Self {
            label: label.into(),
            size,
        }
    }
}

/// One row of `summary.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Row {
    pub benchmark: String,
    pub case: String,
    pub resolution: String,
    pub metric: String,
    #[serde(with = "non_finite")]
    pub value: f64,
    #[serde(with = "non_finite")]
    pub reference: f64,
    /// `100 |value - reference| / |reference|`, or an absolute error when the
    /// reference is zero (then `metric` says `abs`).
    #[serde(with = "non_finite")]
    pub error_pct: f64,
    /// Gate on `error_pct`; `f64::INFINITY` means "reported as measured, not gated".
    #[serde(with = "non_finite")]
    pub tolerance_pct: f64,
    /// Wall seconds of the run that produced this row.
    pub wall_s: f64,
    pub passed: bool,
}

/// JSON has no infinity or NaN (serde_json writes `null`, which does not read
/// back into `f64`): store non-finite values as the strings `inf`, `-inf`, `NaN`.
mod non_finite {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else if v.is_nan() {
            s.serialize_str("NaN")
        } else if *v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum NumberOrTag {
        Number(f64),
        Tag(String),
        Null(()),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(match NumberOrTag::deserialize(d)? {
            NumberOrTag::Number(v) => v,
            NumberOrTag::Tag(t) if t == "inf" => f64::INFINITY,
            NumberOrTag::Tag(t) if t == "-inf" => f64::NEG_INFINITY,
            NumberOrTag::Tag(_) | NumberOrTag::Null(()) => f64::NAN,
        })
    }
}

/// A row as a benchmark produces it; the runner fills benchmark name and wall time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Measurement {
    pub case: String,
    pub metric: String,
    pub value: f64,
    pub reference: f64,
    pub error_pct: f64,
    pub tolerance_pct: f64,
    /// Set when the benchmark times each case itself; otherwise the runner
    /// uses the wall time of the whole `run` call.
    pub wall_s: Option<f64>,
}

impl Measurement {
    /// Relative error in per cent, gated at `tolerance_pct`.
    pub fn relative(
        case: impl Into<String>,
        metric: impl Into<String>,
        value: f64,
        reference: f64,
        tolerance_pct: f64,
    ) -> Self {
        let error_pct = relative_error_pct(value, reference);
        Self {
            case: case.into(),
            metric: metric.into(),
            value,
            reference,
            error_pct,
            tolerance_pct,
            wall_s: None,
        }
    }

    /// A relative-error row that is reported but not gated.
    pub fn reported(
        case: impl Into<String>,
        metric: impl Into<String>,
        value: f64,
        reference: f64,
    ) -> Self {
        Self::relative(case, metric, value, reference, f64::INFINITY)
    }

    /// An absolute-error row (for a zero reference, or where the bar is absolute:
    /// the `metric` name must say `abs`). `error_pct` then holds `|value - reference|`
    /// in the metric's units, and `tolerance_pct` the absolute bar.
    pub fn absolute(
        case: impl Into<String>,
        metric: impl Into<String>,
        value: f64,
        reference: f64,
        tolerance: f64,
    ) -> Self {
        Self {
            case: case.into(),
            metric: metric.into(),
            value,
            reference,
            error_pct: (value - reference).abs(),
            tolerance_pct: tolerance,
            wall_s: None,
        }
    }

    pub fn with_wall_s(mut self, wall_s: f64) -> Self {
        self.wall_s = Some(wall_s);
        self
    }

    /// Passed when the error is finite and within the tolerance.
    pub fn passed(&self) -> bool {
        self.error_pct.is_finite() && self.value.is_finite() && self.error_pct <= self.tolerance_pct
    }
}

/// `100 |value - reference| / |reference|` (NaN-safe: a NaN value gives NaN).
pub fn relative_error_pct(value: f64, reference: f64) -> f64 {
    100.0 * (value - reference).abs() / reference.abs()
}

/// What one `run(resolution)` returns.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RunOutput {
    pub measurements: Vec<Measurement>,
    /// Figures specific to this resolution (time series, height maps ...).
    pub figures: Vec<Figure>,
    /// Free-text notes for the report (what was compared, known shortfalls).
    pub notes: Vec<String>,
    /// Per-stage wall seconds (e.g. "fluid solve", "contacts"), for the report.
    pub stage_seconds: Vec<(String, f64)>,
}

/// Progress callback: the runner prints it on stderr with elapsed time and ETA.
pub trait Progress: Sync {
    /// `case` in progress, fraction done within this resolution (0..=1).
    fn update(&self, case: &str, fraction: f64);
}

/// A progress sink that ignores everything (for tests of the benchmarks themselves).
pub struct NoProgress;
impl Progress for NoProgress {
    fn update(&self, _case: &str, _fraction: f64) {}
}

/// A chapter-4 benchmark of the seed.
pub trait Benchmark: Sync + Send {
    /// The `benchmark` column, e.g. `fractal-profile`.
    fn name(&self) -> &'static str;
    /// Seed section and figure/table, e.g. `4.4, Fig 4.14`.
    fn seed_section(&self) -> &'static str;
    /// One paragraph: what the benchmark reproduces and how.
    fn description(&self) -> &'static str;
    /// The references compared against, with sources.
    fn references(&self) -> Vec<Reference>;
    /// Resolutions for a tier (at least three, for error against run time).
    fn resolutions(&self, tier: Tier) -> Vec<Resolution>;
    /// Run at one resolution; returns the rows (without wall time) and figures.
    fn run(
        &self,
        tier: Tier,
        resolution: &Resolution,
        progress: &dyn Progress,
    ) -> proppant::Result<RunOutput>;
    /// Figures across all resolutions: the analogue of the seed's figure,
    /// computed against reference. Default: none.
    fn summary_figures(&self, _rows: &[Row]) -> Vec<Figure> {
        Vec::new()
    }
    /// The errors the seed itself prints for this benchmark's cases (drawn beside the bars
    /// and listed in the report's accuracy-cost summary). Default: none.
    fn seed_errors(&self) -> Vec<SeedError> {
        Vec::new()
    }
}

/// An error the seed itself reports for a family of cases and one metric: a number printed
/// in the seed (or the relative deviation of a printed value from its printed target),
/// quoted with its section, table or figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedError {
    /// Rows whose case starts with this carry the seed's error (empty: every case).
    pub case_prefix: String,
    /// The metric the seed's error compares with (exact name).
    pub metric: String,
    /// What the number is, short (e.g. "Model A, Di Felice, mean at x/d = 3.2").
    pub what: String,
    /// Per cent, or the metric's units for an `abs` metric (as the rows' `error_pct`).
    pub error_pct: f64,
    /// Where the seed prints it, and the printed text.
    pub source: String,
}

impl SeedError {
    pub fn new(case_prefix: &str, metric: &str, what: &str, error_pct: f64, source: &str) -> Self {
        Self {
            case_prefix: case_prefix.to_string(),
            metric: metric.to_string(),
            what: what.to_string(),
            error_pct,
            source: source.to_string(),
        }
    }

    /// Whether this seed error belongs to rows of `case` and `metric`.
    pub fn applies_to(&self, case: &str, metric: &str) -> bool {
        self.metric == metric && case.starts_with(&self.case_prefix)
    }
}

/// The result of one benchmark over all its resolutions (what the report is made from).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BenchmarkResult {
    pub name: String,
    pub seed_section: String,
    pub description: String,
    pub references: Vec<Reference>,
    pub tier: Tier,
    pub rows: Vec<Row>,
    /// (resolution label, characteristic size, wall seconds) per resolution.
    pub resolutions: Vec<(String, f64, f64)>,
    pub figures: Vec<Figure>,
    pub notes: Vec<String>,
    pub stage_seconds: Vec<(String, f64)>,
    /// Errors from resolutions that failed to run (each also makes a failed row).
    pub errors: Vec<String>,
    /// The git commit of the code that ran (`runner::git_commit` at the run: `-dirty` if a tracked file outside reports/ had changes;
    /// empty in results stored before the field existed).
    #[serde(default)]
    pub commit: String,
    /// The seed's own errors for this benchmark ([`Benchmark::seed_errors`]; empty in results
    /// stored before the field existed).
    #[serde(default)]
    pub seed_errors: Vec<SeedError>,
}

impl BenchmarkResult {
    /// A result of benchmark `name` with nothing recorded yet (the runner and the report's
    /// summary reader fill it).
    pub fn empty(name: &str, tier: Tier) -> Self {
        Self {
            name: name.to_string(),
            seed_section: String::new(),
            description: String::new(),
            references: Vec::new(),
            tier,
            rows: Vec::new(),
            resolutions: Vec::new(),
            figures: Vec::new(),
            notes: Vec::new(),
            stage_seconds: Vec::new(),
            errors: Vec::new(),
            commit: String::new(),
            seed_errors: Vec::new(),
        }
    }

    pub fn passed(&self) -> bool {
        self.errors.is_empty() && self.rows.iter().all(|r| r.passed)
    }
}
