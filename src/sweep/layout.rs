//! What a sweep keeps on disk: the manifest `DIR/cases.toml` (the cases, their values and
//! what `proppant check` derived for each), and per case `DIR/<case>/`: `scene.toml`, the
//! run's `out/`, `log.txt` (the run's stdout and stderr) and `status.toml`, the completion
//! marker the sweep writes only after the run's process has exited.

use super::Sweep;
use crate::scene::CheckReport;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The manifest's file name in the sweep directory.
pub const MANIFEST: &str = "cases.toml";

/// What `proppant check` derived for a case (None where it does not apply).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CheckValues {
    particle_count: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    settling_velocity_m_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    particle_reynolds: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    stokes: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    channel_reynolds: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dem_dt_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    cfd_dt_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    steps_to_end: Option<f64>,
}

impl CheckValues {
    pub(crate) fn from_report(r: &CheckReport) -> Self {
        let finite = |x: f64| x.is_finite().then_some(x);
        Self {
            particle_count: r.particle_count,
            settling_velocity_m_s: r.settling_velocity.value(),
            particle_reynolds: r.particle_reynolds.value(),
            stokes: r.stokes.value(),
            channel_reynolds: r.channel_reynolds.value(),
            dem_dt_s: r.dem_step.as_ref().and_then(|s| finite(s.dt)),
            cfd_dt_s: r.cfd_step.as_ref().and_then(|s| finite(s.dt)),
            steps_to_end: r.steps_to_end.and_then(finite),
        }
    }

    /// Column names (after the `check_` prefix) and values for `cases.csv`.
    pub(crate) fn cells(&self) -> Vec<(&'static str, String)> {
        let show = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:e}"));
        vec![
            ("particle_count", self.particle_count.to_string()),
            ("v_t_m_s", show(self.settling_velocity_m_s)),
            ("Re_p", show(self.particle_reynolds)),
            ("St", show(self.stokes)),
            ("Re_parallel", show(self.channel_reynolds)),
            ("dem_dt_s", show(self.dem_dt_s)),
            ("cfd_dt_s", show(self.cfd_dt_s)),
            ("steps_to_end", show(self.steps_to_end)),
        ]
    }
}

/// One case in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestCase {
    index: usize,
    name: String,
    values: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    replica: Option<u64>,
    check: CheckValues,
}

impl ManifestCase {
    pub fn index(&self) -> usize {
        self.index
    }
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn values(&self) -> &[String] {
        &self.values
    }
    pub fn replica(&self) -> Option<u64> {
        self.replica
    }
    pub(crate) fn check(&self) -> &CheckValues {
        &self.check
    }
}

/// `DIR/cases.toml`: everything `proppant sweep task` and `collect` need of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    sweep: String,
    name: String,
    base: String,
    columns: Vec<String>,
    replicas: bool,
    cases: Vec<ManifestCase>,
}

impl Manifest {
    pub(crate) fn new(sweep: &Sweep) -> Self {
        Self {
            sweep: sweep.file.display().to_string(),
            name: sweep.name.clone(),
            base: sweep.base.display().to_string(),
            columns: sweep.columns.clone(),
            replicas: sweep.replicas,
            cases: sweep
                .cases
                .iter()
                .map(|c| ManifestCase {
                    index: c.index,
                    name: c.name.clone(),
                    values: c.values.clone(),
                    replica: c.replica,
                    check: c.check.clone(),
                })
                .collect(),
        }
    }

    /// Read `DIR/cases.toml`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            detail: format!("{e} (is {} a sweep directory?)", dir.display()),
        })?;
        let manifest: Manifest = toml::from_str(&text).map_err(|e| Error::Io {
            path: path.display().to_string(),
            detail: format!("not a sweep manifest: {}", e.to_string().trim()),
        })?;
        // case names are directory names inside the sweep directory, nothing else
        for (k, c) in manifest.cases.iter().enumerate() {
            let plain = c
                .name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"._+=-".contains(&b));
            if c.index != k || !plain || c.name.is_empty() || c.name.starts_with('.') {
                return Err(Error::invalid(
                    format!("{}: cases[{k}]", path.display()),
                    format!("index {} name {:?}", c.index, c.name),
                    format!("index {k} and a plain directory name (letters, digits, ._+=-, not starting with .)"),
                ));
            }
        }
        Ok(manifest)
    }

    pub(crate) fn write(&self, dir: &Path) -> Result<()> {
        let text = toml::to_string(self).map_err(|e| Error::Io {
            path: dir.join(MANIFEST).display().to_string(),
            detail: e.to_string(),
        })?;
        write_atomic(&dir.join(MANIFEST), text.as_bytes())
    }

    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn columns(&self) -> &[String] {
        &self.columns
    }
    pub fn has_replicas(&self) -> bool {
        self.replicas
    }
    pub fn cases(&self) -> &[ManifestCase] {
        &self.cases
    }

    /// The case with array index `index`, or an error naming the allowed range.
    pub fn case(&self, index: usize, field: &str) -> Result<&ManifestCase> {
        self.cases.get(index).ok_or_else(|| {
            Error::invalid(
                field,
                index,
                format!(
                    "a case index in 0..={} of sweep {}",
                    self.cases.len().saturating_sub(1),
                    self.name
                ),
            )
        })
    }
}

/// How a case ended (the completion marker's content).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum State {
    /// The run exited 0: its outputs are complete.
    Done,
    /// The run exited with an error (recorded, not retried without `--retry-failed`).
    Failed,
}

/// `DIR/<case>/status.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Status {
    state: State,
    wall_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    exit_code: Option<i32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    restarted_from: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

impl Status {
    pub(crate) fn new(
        state: State,
        wall_s: f64,
        exit_code: Option<i32>,
        restarted_from: Option<String>,
        error: Option<String>,
    ) -> Self {
        Self {
            state,
            wall_s,
            exit_code,
            restarted_from,
            error,
        }
    }
    pub fn state(&self) -> State {
        self.state
    }
    pub fn wall_s(&self) -> f64 {
        self.wall_s
    }
    pub fn restarted_from(&self) -> Option<&str> {
        self.restarted_from.as_deref()
    }
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The status of a case directory, if its run has ended (an unreadable marker counts
    /// as none: the case is run again).
    pub fn read(case_dir: &Path) -> Option<Status> {
        let text = std::fs::read_to_string(status_path(case_dir)).ok()?;
        toml::from_str(&text).ok()
    }

    pub(crate) fn write(&self, case_dir: &Path) -> Result<()> {
        let path = status_path(case_dir);
        let text = toml::to_string(self).map_err(|e| Error::Io {
            path: path.display().to_string(),
            detail: e.to_string(),
        })?;
        write_atomic(&path, text.as_bytes())
    }
}

pub fn scene_path(case_dir: &Path) -> PathBuf {
    case_dir.join("scene.toml")
}
pub fn out_dir(case_dir: &Path) -> PathBuf {
    case_dir.join("out")
}
pub fn log_path(case_dir: &Path) -> PathBuf {
    case_dir.join("log.txt")
}
pub fn status_path(case_dir: &Path) -> PathBuf {
    case_dir.join("status.toml")
}

/// The newest checkpoint a run left in `out`: the final `checkpoint.bin` (a run killed after
/// writing it), else the `checkpoint_<step>.bin` of the largest step.
pub fn newest_checkpoint(out: &Path) -> Option<PathBuf> {
    let last = out.join("checkpoint.bin");
    if last.is_file() {
        return Some(last);
    }
    std::fs::read_dir(out)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?;
            let step: u64 = name
                .strip_prefix("checkpoint_")?
                .strip_suffix(".bin")?
                .parse()
                .ok()?;
            Some((step, p))
        })
        .max_by_key(|(step, _)| *step)
        .map(|(_, p)| p)
}

pub(crate) fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::Io {
        path: dir.display().to_string(),
        detail: e.to_string(),
    })
}

/// Write to a temporary file beside `path` and rename it into place, so a reader (or a
/// sweep started after a kill) sees the old file or the new one, never half of one.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let err = |e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, bytes).map_err(err)?;
    std::fs::rename(&tmp, path).map_err(err)
}
