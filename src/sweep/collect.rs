//! `DIR/cases.csv`: one row per case of a sweep, from what each run wrote. Columns: the
//! index and case name, the parameter values (a derived parameter also gives the value its
//! path got), the replica, the status (`done`, `failed`, `incomplete`, `unfinished`,
//! `pending`), the run's wall time, the checkpoint a resumed run restarted from, the error,
//! what `proppant check` derived before the run (`check_*`: particle count, v_t, Re_p, St,
//! Re_||, time steps), and the last row of the run's `series.csv` (`final_*`).

use super::layout::{self, Manifest, State, Status};
use crate::{Error, Result};
use std::path::{Path, PathBuf};

/// The table's file name in the sweep directory.
pub const TABLE: &str = "cases.csv";

/// What `collect` found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CollectSummary {
    pub cases: usize,
    pub done: usize,
    pub failed: usize,
    /// Cases not (or not completely) run yet: unfinished, pending or incomplete.
    pub unfinished: usize,
    pub table: PathBuf,
}

/// The result columns of one case.
struct Row {
    status: String,
    wall: String,
    restarted_from: String,
    error: String,
    results: Vec<(String, String)>,
}

/// The last row of `series.csv` as (column, value) pairs.
fn last_series_row(path: &Path) -> Result<Vec<(String, String)>> {
    let err = |e: &dyn std::fmt::Display| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| err(&e))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| err(&e))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut last = None;
    for record in reader.records() {
        last = Some(record.map_err(|e| err(&e))?);
    }
    let last = last.ok_or_else(|| err(&"no rows"))?;
    Ok(header
        .into_iter()
        .zip(last.iter().map(str::to_string))
        .collect())
}

/// `time.end` of the run's resolved scene (`run.toml`).
fn end_time(path: &Path) -> Result<f64> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    })?;
    let tree: toml::Value = toml::from_str(&text).map_err(|e| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    })?;
    tree.get("time")
        .and_then(|t| t.get("end"))
        .and_then(|e| e.as_float())
        .ok_or_else(|| Error::Io {
            path: path.display().to_string(),
            detail: "no time.end".into(),
        })
}

/// A done case's results, or why its outputs are not complete.
fn results(out: &Path) -> std::result::Result<Vec<(String, String)>, String> {
    let row = last_series_row(&out.join("series.csv")).map_err(|e| e.to_string())?;
    let end = end_time(&out.join("run.toml")).map_err(|e| e.to_string())?;
    let get = |name: &str| {
        row.iter()
            .find(|(k, _)| k == name)
            .and_then(|(_, v)| v.parse::<f64>().ok())
    };
    let (Some(t), Some(dt)) = (get("time_s"), get("dt_s")) else {
        return Err("series.csv has no time_s and dt_s".into());
    };
    // the run stops within a millionth of a step of the end
    if t < end - dt.abs() {
        return Err(format!(
            "series.csv ends at t = {t:e} s before time.end = {end:e} s"
        ));
    }
    Ok(row)
}

fn row_of(case_dir: &Path) -> Row {
    let out = layout::out_dir(case_dir);
    let Some(status) = Status::read(case_dir) else {
        let state = if out.exists() {
            "unfinished"
        } else {
            "pending"
        };
        return Row {
            status: state.into(),
            wall: String::new(),
            restarted_from: String::new(),
            error: String::new(),
            results: Vec::new(),
        };
    };
    let mut row = Row {
        status: String::new(),
        wall: format!("{:.3}", status.wall_s()),
        restarted_from: status.restarted_from().unwrap_or("").to_string(),
        error: status.error().unwrap_or("").to_string(),
        results: Vec::new(),
    };
    match status.state() {
        State::Failed => row.status = "failed".into(),
        State::Done => match results(&out) {
            Ok(r) => {
                row.status = "done".into();
                row.results = r;
            }
            Err(why) => {
                row.status = "incomplete".into();
                row.error = why;
            }
        },
    }
    row
}

/// Gather `DIR/cases.csv` from the sweep laid out in `dir`.
pub fn collect(dir: &Path) -> Result<CollectSummary> {
    let manifest = Manifest::read(dir)?;
    let rows: Vec<Row> = manifest
        .cases()
        .iter()
        .map(|c| row_of(&dir.join(c.name())))
        .collect();
    // result columns: every series column, in the order first seen
    let mut series: Vec<String> = Vec::new();
    for r in &rows {
        for (k, _) in &r.results {
            if !series.contains(k) {
                series.push(k.clone());
            }
        }
    }
    let mut header: Vec<String> = vec!["index".into(), "case".into()];
    header.extend(manifest.columns().iter().cloned());
    if manifest.has_replicas() {
        header.push("replica".into());
    }
    for h in ["status", "wall_s", "restarted_from", "error"] {
        header.push(h.into());
    }
    let check_names: Vec<&str> = super::layout::CheckValues::default()
        .cells()
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    header.extend(check_names.iter().map(|k| format!("check_{k}")));
    header.extend(series.iter().map(|k| format!("final_{k}")));

    let path = dir.join(TABLE);
    let err = |e: &dyn std::fmt::Display| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    };
    let mut text = csv::Writer::from_writer(Vec::new());
    text.write_record(&header).map_err(|e| err(&e))?;
    let mut summary = CollectSummary {
        cases: rows.len(),
        done: 0,
        failed: 0,
        unfinished: 0,
        table: path.clone(),
    };
    for (case, row) in manifest.cases().iter().zip(&rows) {
        match row.status.as_str() {
            "done" => summary.done += 1,
            "failed" => summary.failed += 1,
            _ => summary.unfinished += 1,
        }
        let mut record: Vec<String> = vec![case.index().to_string(), case.name().to_string()];
        record.extend(case.values().iter().cloned());
        if manifest.has_replicas() {
            record.push(case.replica().map_or(String::new(), |r| r.to_string()));
        }
        record.extend([
            row.status.clone(),
            row.wall.clone(),
            row.restarted_from.clone(),
            row.error.clone(),
        ]);
        record.extend(case.check().cells().into_iter().map(|(_, v)| v));
        for k in &series {
            let v = row.results.iter().find(|(name, _)| name == k);
            record.push(v.map_or(String::new(), |(_, v)| v.clone()));
        }
        text.write_record(&record).map_err(|e| err(&e))?;
    }
    let bytes = text.into_inner().map_err(|e| err(&e))?;
    layout::write_atomic(&path, &bytes)?;
    Ok(summary)
}
