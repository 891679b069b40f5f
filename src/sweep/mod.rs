//! `proppant sweep`: a study's grid of cases over one base scene.
//!
//! A sweep file (TOML) names a base scene and the parameters to vary by their path in the
//! scene's TOML (`particles[0].volume_fraction`, `fluid.mean_velocity[0]`,
//! `walls[0].fractal_dimension`), each with a list of values. Parameters are combined as a
//! full grid (the first parameter varies slowest) or zipped (`combine = "zip"`, or the
//! parameters sharing a `group`), with replicas over the random seeds innermost:
//!
//! ```toml
//! base = "rebound_drop.toml"          # relative to the sweep file
//! combine = "grid"                    # or "zip"
//! [set]                               # applied to every case
//! "output.vtk" = false
//! [[parameters]]
//! name = "e"
//! path = "materials[0].restitution"
//! values = [0.5, 0.9]
//! [[parameters]]
//! name = "Re"                         # a derived value: the scene's own formula
//! path = "fluid.mean_velocity[0]"
//! derive = "channel-reynolds"         # u = Re mu / (2 rho_f a), seed eq 2.7
//! values = [10.0, 100.0]
//! [replicas]
//! count = 3                           # seeds base + 0, 1, 2
//! seeds = ["particles[0].seed"]       # default: every random group's and rough wall's seed
//! ```
//!
//! [`Sweep::load`] expands and validates every case (scene parse, `scene::validate`,
//! `scene::check`) before anything is written or run; [`Sweep::write`] lays out
//! `DIR/<case>/scene.toml` and the manifest `DIR/cases.toml`; [`local::run`] runs them with a
//! pool of child processes and resumes after a kill; [`slurm::write_script`] writes a job
//! array instead; [`collect::collect`] gathers `DIR/cases.csv`.

pub mod cli;
pub mod collect;
pub mod layout;
pub mod local;
pub mod path;
pub mod slurm;
pub mod validate;

pub use layout::Manifest;

use crate::{Error, Result};
use path::FieldPath;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The largest number of cases one sweep may expand to.
pub const MAX_CASES: usize = 100_000;

/// How the parameters' lists are combined.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum Combine {
    /// Every combination (ungrouped parameters; each `group` zips its members).
    #[default]
    Grid,
    /// All lists zipped: case k takes the k-th value of every parameter.
    Zip,
}

/// A value computed from the sweep's value with a formula the scene already has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum Derive {
    /// The value is Re_|| = 2 rho_f u a / mu (seed eq 2.7); the path gets u.
    ChannelReynolds,
}

/// `[[parameters]]` of the sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParameterSpec {
    path: String,
    values: Vec<toml::Value>,
    name: Option<String>,
    group: Option<String>,
    derive: Option<Derive>,
}

/// `[replicas]` of the sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ReplicaSpec {
    count: u64,
    seeds: Option<Vec<String>>,
}

/// The sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SweepFile {
    base: String,
    name: Option<String>,
    #[serde(default)]
    combine: Combine,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    parameters: Vec<ParameterSpec>,
    replicas: Option<ReplicaSpec>,
}

/// A parameter after checking: where it goes and its values.
#[derive(Debug, Clone)]
pub(crate) struct Parameter {
    pub(crate) name: String,
    pub(crate) path: FieldPath,
    pub(crate) values: Vec<toml::Value>,
    pub(crate) derive: Option<Derive>,
}

/// One expanded case, validated.
#[derive(Debug, Clone)]
pub struct Case {
    index: usize,
    name: String,
    values: Vec<String>,
    replica: Option<u64>,
    scene_text: String,
    check: layout::CheckValues,
}

impl Case {
    /// Position in the sweep (the Slurm array index).
    pub fn index(&self) -> usize {
        self.index
    }
    /// Directory name: the index and the values (`003_e=0.7_h0=4.5e-3_r1`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The parameter values as `cases.csv` shows them, in [`Sweep::columns`] order.
    pub fn values(&self) -> &[String] {
        &self.values
    }
    /// The replica number (with `[replicas]`).
    pub fn replica(&self) -> Option<u64> {
        self.replica
    }
    /// The complete scene of the case (TOML), as written to `DIR/<case>/scene.toml`.
    pub fn scene_text(&self) -> &str {
        &self.scene_text
    }
}

/// An expanded, validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    file: PathBuf,
    name: String,
    base: PathBuf,
    columns: Vec<String>,
    replicas: bool,
    cases: Vec<Case>,
}

impl Sweep {
    /// Read a sweep file, expand its cases and validate every one (scene parse, validation
    /// and `proppant check`'s build of the particles) before anything is written. The first
    /// refused case is named with its field, value and allowed range.
    pub fn load(file: &Path) -> Result<Sweep> {
        let label = file.display().to_string();
        let text = std::fs::read_to_string(file).map_err(|e| Error::Io {
            path: label.clone(),
            detail: e.to_string(),
        })?;
        Self::from_toml_str(&text, file)
    }

    /// [`Sweep::load`] from text; `file` names the sweep file (its directory anchors `base`).
    pub fn from_toml_str(text: &str, file: &Path) -> Result<Sweep> {
        let label = file.display().to_string();
        let spec: SweepFile = toml::from_str(text).map_err(|e| {
            Error::invalid(
                &label,
                "the sweep file",
                format!("valid sweep TOML: {}", e.to_string().trim()),
            )
        })?;
        let dir = file.parent().unwrap_or(Path::new(""));
        let base = absolute(&dir.join(&spec.base));
        let base_text = std::fs::read_to_string(&base).map_err(|e| {
            Error::invalid(
                format!("{label}: base"),
                format!("{:?} ({}: {e})", spec.base, base.display()),
                "a readable scene file, relative to the sweep file",
            )
        })?;
        let base_tree: toml::Value = toml::from_str(&base_text).map_err(|e| {
            Error::invalid(
                base.display().to_string(),
                "the base scene",
                format!("valid scene TOML: {}", e.to_string().trim()),
            )
        })?;
        let checked = validate::check_sweep_file(&spec, &base_tree, &label)?;
        let name = spec.name.clone().unwrap_or_else(|| {
            file.file_stem()
                .map_or("sweep".to_string(), |s| s.to_string_lossy().into_owned())
        });
        let combos = combinations(&checked.axes, checked.total / checked.replicas.len());
        let width = checked.total.saturating_sub(1).to_string().len().max(3);
        let mut columns: Vec<String> = Vec::new();
        for p in &checked.parameters {
            columns.push(p.name.clone());
            if p.derive.is_some() {
                columns.push(p.path.to_string());
            }
        }
        let sweep_file = absolute(file);
        let base_dir = base.parent().unwrap_or(Path::new("")).to_path_buf();
        let mut cases = Vec::with_capacity(checked.total);
        for combo in &combos {
            for replica in &checked.replicas {
                let index = cases.len();
                let mut tree = checked.tree.clone();
                let mut values = Vec::new();
                let mut name_parts = vec![format!("{index:0width$}")];
                for (p, &k) in checked.parameters.iter().zip(combo) {
                    let v = &p.values[k];
                    values.push(path::show(v));
                    name_parts.push(format!("{}={}", p.name, name_value(v)));
                }
                let replica_no = replica.as_ref().map(|r| r.number);
                if let Some(r) = replica {
                    name_parts.push(format!("r{}", r.number));
                }
                let case_name = sanitize(&name_parts.join("_"));
                let case_label = format!("{label}: case {case_name}");
                let derived = validate::apply_case(
                    &mut tree,
                    &checked.parameters,
                    combo,
                    replica.as_ref(),
                    &base_dir,
                    &case_label,
                )?;
                // the derived values' columns follow their parameter's
                let mut full = Vec::with_capacity(columns.len());
                let mut d = derived.into_iter();
                for (p, v) in checked.parameters.iter().zip(values) {
                    full.push(v);
                    if p.derive.is_some() {
                        full.push(d.next().map_or(String::new(), |u| format!("{u:e}")));
                    }
                }
                let header = format!(
                    "# case {case_name} of sweep {name} ({}), base {}\n",
                    sweep_file.display(),
                    base.display()
                );
                let body = toml::to_string(&tree).map_err(|e| Error::Io {
                    path: case_label.clone(),
                    detail: e.to_string(),
                })?;
                let scene_text = format!("{header}{body}");
                let check = validate::check_case(&scene_text, &case_label)?;
                cases.push(Case {
                    index,
                    name: case_name,
                    values: full,
                    replica: replica_no,
                    scene_text,
                    check,
                });
            }
        }
        Ok(Sweep {
            file: sweep_file,
            name,
            base,
            columns,
            replicas: spec.replicas.is_some(),
            cases,
        })
    }

    /// The sweep's name (the file's `name`, or its stem).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The parameter columns of `cases.csv` (a derived parameter adds its path's column).
    pub fn columns(&self) -> &[String] {
        &self.columns
    }
    /// The cases in order.
    pub fn cases(&self) -> &[Case] {
        &self.cases
    }
    /// The base scene (absolute path).
    pub fn base(&self) -> &Path {
        &self.base
    }

    /// Lay the sweep out in `dir`: `DIR/<case>/scene.toml` for every case and the manifest
    /// `DIR/cases.toml`. A case directory already holding another `scene.toml` (the sweep
    /// file or base scene changed since) is refused before anything is written.
    pub fn write(&self, dir: &Path) -> Result<Manifest> {
        for case in &self.cases {
            let scene = dir.join(&case.name).join("scene.toml");
            if let Ok(existing) = std::fs::read_to_string(&scene) {
                if existing != case.scene_text {
                    return Err(Error::invalid(
                        scene.display().to_string(),
                        "a scene other than the sweep's case",
                        format!(
                            "the case {} as {} gives it now (the sweep file or base scene changed \
                             since {} was written): use another --out, or remove the case directory",
                            case.name,
                            self.file.display(),
                            dir.display()
                        ),
                    ));
                }
            }
        }
        for case in &self.cases {
            let case_dir = dir.join(&case.name);
            layout::create_dir(&case_dir)?;
            let scene = case_dir.join("scene.toml");
            if !scene.exists() {
                layout::write_atomic(&scene, case.scene_text.as_bytes())?;
            }
        }
        let manifest = Manifest::new(self);
        manifest.write(dir)?;
        Ok(manifest)
    }
}

/// The replica a case belongs to: its number and the seeds' values.
#[derive(Debug, Clone)]
pub(crate) struct Replica {
    pub(crate) number: u64,
    pub(crate) seeds: Vec<(FieldPath, i64)>,
}

/// Index tuples (one index per parameter) of every combination, the first axis slowest.
/// `axes` lists, per axis, the parameters it moves together and its length.
fn combinations(axes: &[(Vec<usize>, usize)], total: usize) -> Vec<Vec<usize>> {
    let parameters: usize = axes.iter().map(|(members, _)| members.len()).sum();
    let mut out = Vec::with_capacity(total);
    let mut counter = vec![0usize; axes.len()];
    loop {
        let mut combo = vec![0usize; parameters];
        for ((members, _), &k) in axes.iter().zip(&counter) {
            for &p in members {
                combo[p] = k;
            }
        }
        out.push(combo);
        // odometer: the last axis fastest
        let mut a = axes.len();
        loop {
            if a == 0 {
                return out;
            }
            a -= 1;
            counter[a] += 1;
            if counter[a] < axes[a].1 {
                break;
            }
            counter[a] = 0;
        }
    }
}

/// A value in a case name: floats compact (`4.5e-3`), others as [`path::show`].
fn name_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) if *x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) => {
            format!("{x:e}")
        }
        _ => path::show(v),
    }
}

/// A directory name: letters, digits and `._+=-` kept, anything else `-`; at most 120 bytes
/// (the index prefix keeps names unique).
fn sanitize(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._+=-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    s.truncate(120);
    s
}

/// `path` made absolute (canonical when it exists).
pub(crate) fn absolute(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    if path.is_absolute() {
        return path.to_path_buf();
    }
    std::env::current_dir()
        .map(|d| d.join(path))
        .unwrap_or_else(|_| path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_run_the_last_axis_fastest_and_zip_within_an_axis() {
        // parameters 0 and 2 zipped (length 2), parameter 1 alone (length 3)
        let c = combinations(&[(vec![0, 2], 2), (vec![1], 3)], 6);
        assert_eq!(c.len(), 6);
        assert_eq!(c[0], vec![0, 0, 0]);
        assert_eq!(c[1], vec![0, 1, 0]);
        assert_eq!(c[3], vec![1, 0, 1]);
        assert_eq!(c[5], vec![1, 2, 1]);
        assert_eq!(combinations(&[], 1), vec![Vec::<usize>::new()]);
    }

    #[test]
    fn names_are_safe_directory_names() {
        assert_eq!(
            sanitize("003_e=0.5_m=sand stone/x"),
            "003_e=0.5_m=sand-stone-x"
        );
        assert_eq!(name_value(&toml::Value::Float(4.5e-5)), "4.5e-5");
        assert_eq!(name_value(&toml::Value::Float(4.5e-3)), "0.0045");
        assert_eq!(name_value(&toml::Value::Float(0.7)), "0.7");
    }
}
