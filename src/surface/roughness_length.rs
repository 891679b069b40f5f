//! The roughness-length estimator of the profile fractal dimension
//! (Malinverno 1990; seed section 4.4, eq 4.3).
//!
//! For a window of P samples (width w = P * spacing) a least-squares line is
//! fitted to the heights in each window position; the window's roughness is
//! `sqrt(sum residual^2 / (P - 2))` (the residual mean is zero for a
//! least-squares line), and RMS(w) is the mean over the window positions
//! (eq 4.3). RMS(w) ~ w^H for a self-affine profile, so the log-log slope gives
//! the Hurst exponent H and D_profile = 2 - H (seed eq 2.12).
//!
//! Window sizes are `window_sizes` integers spaced evenly in log between
//! `min_window_points` and `max_window_fraction * N`; windows slide by
//! `ceil(P * (1 - overlap_fraction))` samples.

use super::DimensionEstimate;
use crate::analysis::linear_fit;
use crate::{Error, Result};

/// Roughness-length settings (the fit band is the window-size range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoughnessLengthOptions {
    /// Smallest window, in samples (>= 4).
    pub min_window_points: usize,
    /// Largest window as a fraction of the profile length, in (0, 1].
    pub max_window_fraction: f64,
    /// Number of window sizes (log-spaced, duplicates after rounding dropped), >= 2.
    pub window_sizes: usize,
    /// Overlap of consecutive window positions, fraction of a window in [0, 1).
    pub overlap_fraction: f64,
}

impl Default for RoughnessLengthOptions {
    /// Windows of 8 samples to N/4, 16 sizes, 75 % overlap.
    fn default() -> Self {
        Self {
            min_window_points: 8,
            max_window_fraction: 0.25,
            window_sizes: 16,
            overlap_fraction: 0.75,
        }
    }
}

impl RoughnessLengthOptions {
    fn validate(&self, points: usize) -> Result<Vec<usize>> {
        if self.min_window_points < 4 {
            return Err(Error::invalid(
                "roughness_length.min_window_points",
                self.min_window_points,
                ">= 4",
            ));
        }
        if !(self.max_window_fraction > 0.0 && self.max_window_fraction <= 1.0) {
            return Err(Error::invalid(
                "roughness_length.max_window_fraction",
                self.max_window_fraction,
                "(0, 1]",
            ));
        }
        if self.window_sizes < 2 {
            return Err(Error::invalid(
                "roughness_length.window_sizes",
                self.window_sizes,
                ">= 2",
            ));
        }
        if !(self.overlap_fraction >= 0.0 && self.overlap_fraction < 1.0) {
            return Err(Error::invalid(
                "roughness_length.overlap_fraction",
                self.overlap_fraction,
                "[0, 1)",
            ));
        }
        let largest = (self.max_window_fraction * points as f64).floor() as usize;
        if largest <= self.min_window_points {
            return Err(Error::invalid(
                "profile points (for roughness-length)",
                points,
                format!(
                    "enough that max_window_fraction * N > min_window_points = {}",
                    self.min_window_points
                ),
            ));
        }
        let (lo, hi) = ((self.min_window_points as f64).ln(), (largest as f64).ln());
        let mut sizes: Vec<usize> = (0..self.window_sizes)
            .map(|i| {
                let t = i as f64 / (self.window_sizes - 1) as f64;
                (lo + t * (hi - lo)).exp().round() as usize
            })
            .collect();
        sizes.dedup();
        Ok(sizes)
    }
}

/// RMS(w) of eq 4.3 for windows of `window_points` samples sliding by `step`.
fn rms_of_window(profile: &[f64], window_points: usize, step: usize) -> f64 {
    let p = window_points as f64;
    // Window-local abscissa j = 0..P-1: its mean and centred sum of squares are exact.
    let x_mean = 0.5 * (p - 1.0);
    let sxx = p * (p * p - 1.0) / 12.0;
    let mut total = 0.0;
    let mut count = 0usize;
    let mut start = 0;
    while start + window_points <= profile.len() {
        let w = &profile[start..start + window_points];
        let z_mean = w.iter().sum::<f64>() / p;
        let mut sxz = 0.0;
        for (j, &z) in w.iter().enumerate() {
            sxz += (j as f64 - x_mean) * (z - z_mean);
        }
        let slope = sxz / sxx;
        // Residual sum of squares about the least-squares line (second pass, no cancellation).
        let residual: f64 = w
            .iter()
            .enumerate()
            .map(|(j, &z)| {
                let r = z - z_mean - slope * (j as f64 - x_mean);
                r * r
            })
            .sum();
        total += (residual / (p - 2.0)).sqrt(); // eq 4.3 inner term
        count += 1;
        start += step;
    }
    total / count as f64 // eq 4.3 outer mean over the n_w windows
}

/// The (window width [m], RMS(w)) pairs of eq 4.3 for a profile.
pub fn roughness_length_curve(
    profile: &[f64],
    spacing: f64,
    options: &RoughnessLengthOptions,
) -> Result<Vec<(f64, f64)>> {
    crate::error::require_positive("profile spacing", spacing)?;
    if profile.iter().any(|z| !z.is_finite()) {
        return Err(Error::invalid(
            "profile heights",
            "non-finite",
            "finite values",
        ));
    }
    let sizes = options.validate(profile.len())?;
    Ok(sizes
        .iter()
        .map(|&w| {
            let step = ((w as f64 * (1.0 - options.overlap_fraction)).ceil() as usize).max(1);
            (w as f64 * spacing, rms_of_window(profile, w, step))
        })
        .collect())
}

/// Profile fractal dimension by roughness-length: D = 2 - H, H the log-log
/// slope of RMS(w) against w (Malinverno 1990; seed eq 4.3 and section 4.4).
pub fn roughness_length_dimension(
    profile: &[f64],
    spacing: f64,
    options: &RoughnessLengthOptions,
) -> Result<DimensionEstimate> {
    let curve = roughness_length_curve(profile, spacing, options)?;
    let mut log_w = Vec::with_capacity(curve.len());
    let mut log_rms = Vec::with_capacity(curve.len());
    for &(w, rms) in &curve {
        if rms > 0.0 {
            log_w.push(w.ln());
            log_rms.push(rms.ln());
        }
    }
    let line = linear_fit(&log_w, &log_rms)?;
    Ok(DimensionEstimate {
        dimension: 2.0 - line.slope,
        slope: line.slope,
        r_squared: line.r_squared,
        fit_points: log_w.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_line_has_zero_roughness_and_parabola_slope_two() {
        let line: Vec<f64> = (0..256).map(|j| 0.3 * j as f64 - 2.0).collect();
        let curve = roughness_length_curve(&line, 1.0, &Default::default()).unwrap();
        assert!(curve.iter().all(|&(_, r)| r < 1e-9));
        // The residual of a z = a j^2 about its least-squares line on P points is the
        // orthogonal quadratic, sum = a^2 P (P^2 - 1)(P^2 - 4) / 180, at every position.
        let a = 1e-4;
        let parabola: Vec<f64> = (0..256).map(|j| a * (j as f64).powi(2)).collect();
        let curve = roughness_length_curve(&parabola, 1.0, &Default::default()).unwrap();
        for (w, rms) in curve {
            let p = w;
            let exact = a * (p * (p * p - 1.0) * (p * p - 4.0) / (180.0 * (p - 2.0))).sqrt();
            assert!(
                (rms - exact).abs() < 1e-9 * exact,
                "P = {p}: {rms} vs {exact}"
            );
        }
    }

    #[test]
    fn refuses_short_profiles_and_bad_options() {
        assert!(roughness_length_dimension(&[0.0; 32], 1.0, &Default::default()).is_err());
        let o = RoughnessLengthOptions {
            min_window_points: 2,
            ..Default::default()
        };
        assert!(roughness_length_dimension(&[0.0; 512], 1.0, &o).is_err());
    }
}
