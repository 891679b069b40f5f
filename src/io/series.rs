//! CSV time series of global quantities (one row per output step).

use crate::{Error, Result};
use std::path::Path;

/// A CSV file with a fixed header, appended one row at a time.
pub struct TimeSeries {
    writer: csv::Writer<std::fs::File>,
    columns: usize,
    path: String,
}

impl TimeSeries {
    /// Create (truncate) `path` and write the header.
    pub fn create(path: &Path, header: &[&str]) -> Result<Self> {
        let err = |e: &dyn std::fmt::Display| Error::Io {
            path: path.display().to_string(),
            detail: e.to_string(),
        };
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
        }
        let mut writer = csv::Writer::from_path(path).map_err(|e| err(&e))?;
        writer.write_record(header).map_err(|e| err(&e))?;
        Ok(Self {
            writer,
            columns: header.len(),
            path: path.display().to_string(),
        })
    }

    /// Continue a series after a restart: keep the rows of an existing `path` whose
    /// first column (time) is at most `until` (rows written after the checkpoint by an
    /// interrupted run are dropped), then append. A missing file or one with another
    /// header starts afresh.
    pub fn resume(path: &Path, header: &[&str], until: f64) -> Result<Self> {
        let kept: Vec<Vec<String>> = match csv::Reader::from_path(path) {
            Ok(mut reader) => {
                let same_header = reader
                    .headers()
                    .map(|h| h.iter().eq(header.iter().copied()))
                    .unwrap_or(false);
                if same_header {
                    reader
                        .records()
                        .filter_map(|r| r.ok())
                        .filter(|r| {
                            r.get(0)
                                .and_then(|t| t.parse::<f64>().ok())
                                .is_some_and(|t| t <= until)
                        })
                        .map(|r| r.iter().map(str::to_string).collect())
                        .collect()
                } else {
                    Vec::new()
                }
            }
            Err(_) => Vec::new(),
        };
        // the kept rows go to a temporary file renamed over `path`, so a run killed while
        // resuming leaves the old series whole (the writer keeps the renamed file open)
        let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
        tmp_name.push(".tmp");
        let tmp = path.with_file_name(tmp_name);
        let mut series = Self::create(&tmp, header)?;
        for row in kept {
            series.writer.write_record(&row).map_err(|e| Error::Io {
                path: series.path.clone(),
                detail: e.to_string(),
            })?;
        }
        series.flush()?;
        std::fs::rename(&tmp, path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            detail: e.to_string(),
        })?;
        series.path = path.display().to_string();
        Ok(series)
    }

    /// Append a row; its length must match the header.
    pub fn push(&mut self, values: &[f64]) -> Result<()> {
        if values.len() != self.columns {
            return Err(Error::Io {
                path: self.path.clone(),
                detail: format!(
                    "row of {} values for {} columns",
                    values.len(),
                    self.columns
                ),
            });
        }
        self.writer
            .write_record(values.iter().map(|v| format!("{v:e}")))
            .map_err(|e| Error::Io {
                path: self.path.clone(),
                detail: e.to_string(),
            })
    }

    /// Flush buffered rows to disk (also done on drop by the csv writer).
    pub fn flush(&mut self) -> Result<()> {
        self.writer.flush().map_err(|e| Error::Io {
            path: self.path.clone(),
            detail: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_must_match_header() {
        let path = std::env::temp_dir().join(format!("proppant-series-{}.csv", std::process::id()));
        let mut s = TimeSeries::create(&path, &["time_s", "kinetic_energy_J"]).unwrap();
        s.push(&[0.0, 1.5e-9]).unwrap();
        assert!(s.push(&[1.0]).is_err());
        s.flush().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().next(), Some("time_s,kinetic_energy_J"));
        assert_eq!(text.lines().nth(1), Some("0e0,1.5e-9"));
        let _ = std::fs::remove_file(path);
    }
}
