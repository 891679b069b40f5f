//! `proppant sweep --slurm`: instead of running, write `DIR/sweep.sbatch`, a Slurm job-array
//! script with one array task per case. Each task runs `proppant sweep task DIR --index
//! $SLURM_ARRAY_TASK_ID`, which runs `proppant run DIR/<case>/scene.toml --out
//! DIR/<case>/out` (from the case's newest checkpoint when a requeued task finds one) and
//! writes the case's `status.toml`, as a local sweep does; `proppant sweep collect DIR` then
//! writes `DIR/cases.csv`.

use super::layout::{self, Manifest};
use super::local::{self, Ended};
use crate::{Error, Result};
use std::path::{Path, PathBuf};

/// The script's file name in the sweep directory.
pub const SCRIPT: &str = "sweep.sbatch";

/// Resources of each array task.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    /// The `proppant` executable the tasks run (absolute; `PROPPANT` in the environment of
    /// the job overrides it).
    pub exe: PathBuf,
    /// `--cpus-per-task`, also the runs' `RAYON_NUM_THREADS`.
    pub threads_per_run: usize,
    /// `--time` per task (`[D-]HH:MM:SS` or minutes).
    pub time: String,
    /// `--mem` per task (e.g. `4G`).
    pub mem: Option<String>,
    pub partition: Option<String>,
    pub account: Option<String>,
    /// At most this many tasks at once (`--array=0-N%K`).
    pub max_concurrent: Option<usize>,
}

/// Refuse an option value that would not be a plain `#SBATCH` word.
fn word(option: &str, value: &str, allowed: &str, ok: impl Fn(char) -> bool) -> Result<()> {
    if value.is_empty() || !value.chars().all(ok) {
        return Err(Error::invalid(option, format!("{value:?}"), allowed));
    }
    Ok(())
}

/// A path or word quoted for bash.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Write `DIR/sweep.sbatch` for the sweep laid out in `dir` (absolute paths throughout, so
/// the job may be submitted from anywhere).
pub fn write_script(dir: &Path, manifest: &Manifest, options: &SlurmOptions) -> Result<PathBuf> {
    if options.threads_per_run == 0 {
        return Err(Error::invalid("--threads-per-run", 0, ">= 1"));
    }
    word(
        "--time",
        &options.time,
        "a Slurm time such as 01:30:00, 2-00:00:00 or 90 (minutes)",
        |c| c.is_ascii_digit() || c == ':' || c == '-',
    )?;
    if let Some(m) = &options.mem {
        word("--mem", m, "a Slurm memory such as 4G or 500M", |c| {
            c.is_ascii_alphanumeric()
        })?;
    }
    for (option, value) in [
        ("--partition", &options.partition),
        ("--account", &options.account),
    ] {
        if let Some(v) = value {
            word(option, v, "letters, digits and _ . , -", |c| {
                c.is_ascii_alphanumeric() || "_.,-".contains(c)
            })?;
        }
    }
    if options.max_concurrent == Some(0) {
        return Err(Error::invalid("--max-concurrent", 0, ">= 1"));
    }
    let dir = super::absolute(dir);
    let shown = dir.display().to_string();
    if shown.chars().any(char::is_whitespace) {
        return Err(Error::invalid(
            "--out",
            format!("{shown:?}"),
            "a directory path without whitespace for --slurm (#SBATCH lines take no quotes)",
        ));
    }
    let n = manifest.cases().len();
    let job: String = manifest
        .name()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "_.-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    let mut array = format!("0-{}", n.saturating_sub(1));
    if let Some(k) = options.max_concurrent {
        array.push_str(&format!("%{k}"));
    }
    let mut s = String::new();
    s.push_str("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name=proppant-{job}\n"));
    s.push_str(&format!("#SBATCH --array={array}\n"));
    s.push_str("#SBATCH --ntasks=1\n");
    s.push_str(&format!(
        "#SBATCH --cpus-per-task={}\n",
        options.threads_per_run
    ));
    s.push_str(&format!("#SBATCH --time={}\n", options.time));
    if let Some(m) = &options.mem {
        s.push_str(&format!("#SBATCH --mem={m}\n"));
    }
    if let Some(p) = &options.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(a) = &options.account {
        s.push_str(&format!("#SBATCH --account={a}\n"));
    }
    s.push_str(&format!("#SBATCH --output={shown}/slurm-%A_%a.log\n"));
    s.push_str(&format!(
        "#\n# proppant sweep {} ({n} cases), written by `proppant sweep --slurm`.\n\
         # Submit: sbatch {shown}/{SCRIPT}\n\
         # Gather: proppant sweep collect {shown}   (writes {shown}/cases.csv)\n\
         # Task k runs `proppant run <case>/scene.toml --out <case>/out` on case k below (from\n\
         # its newest checkpoint when a requeued task finds one) and writes <case>/status.toml.\n",
        manifest.name()
    ));
    for c in manifest.cases() {
        s.push_str(&format!("#   {:>5}  {}\n", c.index(), c.name()));
    }
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "PROPPANT=\"${{PROPPANT:-{}}}\"\n",
        options.exe.display().to_string().replace('"', "\\\"")
    ));
    s.push_str(&format!(
        "export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"\n",
        options.threads_per_run
    ));
    s.push_str(&format!(
        "exec \"$PROPPANT\" sweep task {} --index \"${{SLURM_ARRAY_TASK_ID:?not a Slurm array task: SLURM_ARRAY_TASK_ID is unset}}\"\n",
        quote(&shown)
    ));
    let path = dir.join(SCRIPT);
    layout::write_atomic(&path, s.as_bytes())?;
    Ok(path)
}

/// One array task: run case `index` of the sweep in `dir` to its end (skipped when finished
/// before). Returns the message of a failed or killed run as the error.
pub fn run_task(dir: &Path, index: usize, exe: &Path) -> Result<()> {
    let manifest = Manifest::read(dir)?;
    let case = manifest.case(index, "SLURM_ARRAY_TASK_ID (--index)")?;
    let case_dir = dir.join(case.name());
    match local::run_one(exe, &case_dir, false)? {
        Ended::Recorded(s) if s.state() == layout::State::Done => Ok(()),
        Ended::Recorded(s) => Err(Error::Fault(format!(
            "case {}: {}",
            case.name(),
            s.error().unwrap_or("failed")
        ))),
        Ended::Killed(why) => Err(Error::Fault(format!("case {}: {why}", case.name()))),
    }
}
