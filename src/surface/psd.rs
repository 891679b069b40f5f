//! The 1-D power spectral density by Welch's method (Welch 1967, as in SciPy's
//! `scipy.signal.welch`, which the seed used, section 4.4) and the profile
//! fractal dimension from a least-squares log-log slope: PSD ~ k^-beta,
//! D_profile = (5 - beta)/2 (seed section 2.1.4).
//!
//! Welch's method as implemented here: the profile is cut into segments of
//! `segment_points` samples overlapping by `overlap_points`; each segment has
//! its mean removed (SciPy's `detrend='constant'`), is multiplied by a periodic
//! Hann window, and its one-sided periodogram `2 |X_m|^2 / (f_s sum w^2)` is
//! averaged over segments. Wavenumbers are `m / (segment_points * spacing)`
//! [cycles/m]. The fit uses segment bins `fit_min_bin ..= fit_max_fraction * segment_points/2`
//! (the Nyquist bin is never used).

use super::DimensionEstimate;
use crate::analysis::linear_fit;
use crate::{Error, Result};
use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// Window applied to each Welch segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Window {
    /// Periodic Hann window `0.5 - 0.5 cos(2 pi j / L)` (SciPy's default).
    Hann,
    /// No window.
    Rectangular,
}

/// Trend removed from each Welch segment before windowing (SciPy's `detrend`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detrend {
    /// Subtract the segment mean (`detrend='constant'`).
    Constant,
    /// Subtract the segment's least-squares line (`detrend='linear'`).
    Linear,
}

/// Welch PSD settings and the fit band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsdOptions {
    /// Samples per segment; `None` means the whole profile (one segment).
    pub segment_points: Option<usize>,
    /// Overlap between consecutive segments as a fraction of a segment, in [0, 1).
    pub overlap_fraction: f64,
    pub window: Window,
    pub detrend: Detrend,
    /// Lowest segment bin used in the slope fit (>= 1; bin 0 is the mean).
    pub fit_min_bin: usize,
    /// Highest fitted bin as a fraction of the Nyquist bin, in (0, 1]; the
    /// Nyquist bin itself is always left out.
    pub fit_max_fraction: f64,
}

impl Default for PsdOptions {
    /// One segment spanning the whole profile (a Hann-windowed periodogram; set
    /// `segment_points` for Welch averaging of shorter segments, 50 % overlap),
    /// mean removed, fit over bins 4 ..= 0.35 * Nyquist. Why this band:
    /// - below bin 4 the Hann main lobe (half-width 2 bins) mixes the steep
    ///   low-wavenumber power into the estimate and biases beta high;
    /// - a profile cut through a band-limited 2-D surface (`spectral2d`) has
    ///   PSD(k) = sum over the perpendicular wavenumbers up to Nyquist only, which
    ///   falls below the power law by ~ (k/k_Nyquist)^(1+2H); above ~ 0.35 k_Nyquist
    ///   that bias exceeds 0.005 in D.
    ///
    /// The longest segment puts the Hann bias at the lowest wavenumbers; the
    /// variance of one periodogram is handled by averaging many profiles.
    fn default() -> Self {
        Self {
            segment_points: None,
            overlap_fraction: 0.5,
            window: Window::Hann,
            detrend: Detrend::Constant,
            fit_min_bin: 4,
            fit_max_fraction: 0.35,
        }
    }
}

/// A one-sided PSD: wavenumber [1/m] and density [height^2 m] per bin (bin 0 = mean).
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    pub wavenumber: Vec<f64>,
    pub density: Vec<f64>,
    /// Number of averaged segments.
    pub segments: usize,
}

/// A reusable Welch estimator for profiles of one length (plan and buffers held).
pub struct PsdEstimator {
    points: usize,
    segment: usize,
    step: usize,
    options: PsdOptions,
    window: Vec<f64>,
    window_power: f64,
    plan: Arc<dyn RealToComplex<f64>>,
    buffer: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    psd: Vec<f64>,
    log_k: Vec<f64>,
    log_p: Vec<f64>,
}

impl PsdEstimator {
    /// An estimator for profiles of `points` samples.
    pub fn new(points: usize, options: PsdOptions) -> Result<Self> {
        if points < 8 {
            return Err(Error::invalid("profile points", points, ">= 8"));
        }
        let segment = options.segment_points.unwrap_or(points);
        if segment < 8 || segment > points {
            return Err(Error::invalid(
                "psd.segment_points",
                segment,
                format!("[8, {points}] (the profile length)"),
            ));
        }
        if !(options.overlap_fraction >= 0.0 && options.overlap_fraction < 1.0) {
            return Err(Error::invalid(
                "psd.overlap_fraction",
                options.overlap_fraction,
                "[0, 1)",
            ));
        }
        if !(options.fit_max_fraction > 0.0 && options.fit_max_fraction <= 1.0) {
            return Err(Error::invalid(
                "psd.fit_max_fraction",
                options.fit_max_fraction,
                "(0, 1]",
            ));
        }
        let nyquist = segment / 2;
        let top = fit_top_bin(segment, options.fit_max_fraction);
        if options.fit_min_bin < 1 || top < options.fit_min_bin + 1 {
            return Err(Error::invalid(
                "psd.fit_min_bin",
                options.fit_min_bin,
                format!(
                    "[1, {}] (two fitted bins below Nyquist bin {nyquist})",
                    top.max(2) - 1
                ),
            ));
        }
        let overlap = (options.overlap_fraction * segment as f64).round() as usize;
        let step = (segment - overlap.min(segment - 1)).max(1);
        let window: Vec<f64> = (0..segment)
            .map(|j| match options.window {
                // Periodic Hann window (SciPy get_window('hann', L, fftbins=True)).
                Window::Hann => {
                    0.5 - 0.5 * (std::f64::consts::TAU * j as f64 / segment as f64).cos()
                }
                Window::Rectangular => 1.0,
            })
            .collect();
        let window_power = window.iter().map(|w| w * w).sum::<f64>();
        let plan = RealFftPlanner::<f64>::new().plan_fft_forward(segment);
        let buffer = plan.make_input_vec();
        let spectrum = plan.make_output_vec();
        let scratch = plan.make_scratch_vec();
        Ok(Self {
            points,
            segment,
            step,
            options,
            window,
            window_power,
            plan,
            buffer,
            spectrum,
            scratch,
            psd: vec![0.0; nyquist + 1],
            log_k: Vec::with_capacity(nyquist),
            log_p: Vec::with_capacity(nyquist),
        })
    }

    /// Samples per Welch segment.
    pub fn segment_points(&self) -> usize {
        self.segment
    }

    /// Number of segments averaged for a profile of this estimator's length.
    pub fn segments(&self) -> usize {
        (self.points - self.segment) / self.step + 1
    }

    /// Welch-average the one-sided PSD into the internal buffer (bins 0..=segment/2).
    fn accumulate(&mut self, profile: &[f64], spacing: f64) -> Result<()> {
        if profile.len() != self.points {
            return Err(Error::invalid(
                "profile length",
                profile.len(),
                format!("= {} (the estimator's length)", self.points),
            ));
        }
        crate::error::require_positive("profile spacing", spacing)?;
        if profile.iter().any(|z| !z.is_finite()) {
            return Err(Error::invalid(
                "profile heights",
                "non-finite",
                "finite values",
            ));
        }
        self.psd.iter_mut().for_each(|p| *p = 0.0);
        let segments = self.segments();
        let sampling_rate = 1.0 / spacing;
        for s in 0..segments {
            let seg = &profile[s * self.step..s * self.step + self.segment];
            let p = self.segment as f64;
            let mean = seg.iter().sum::<f64>() / p;
            let slope = match self.options.detrend {
                Detrend::Constant => 0.0,
                Detrend::Linear => {
                    // least-squares slope about the segment centre
                    let x_mean = 0.5 * (p - 1.0);
                    let sxx = p * (p * p - 1.0) / 12.0;
                    let sxz: f64 = seg
                        .iter()
                        .enumerate()
                        .map(|(j, &z)| (j as f64 - x_mean) * (z - mean))
                        .sum();
                    sxz / sxx
                }
            };
            let x_mean = 0.5 * (p - 1.0);
            for (j, ((b, &z), &w)) in self
                .buffer
                .iter_mut()
                .zip(seg)
                .zip(&self.window)
                .enumerate()
            {
                *b = (z - mean - slope * (j as f64 - x_mean)) * w;
            }
            self.plan
                .process_with_scratch(&mut self.buffer, &mut self.spectrum, &mut self.scratch)
                .map_err(|e| Error::Numerical {
                    context: "Welch segment FFT".into(),
                    detail: e.to_string(),
                })?;
            for (p, c) in self.psd.iter_mut().zip(&self.spectrum) {
                *p += c.norm_sqr();
            }
        }
        // One-sided density scaling (Welch 1967; SciPy scaling='density').
        let nyquist = self.segment / 2;
        let norm = 1.0 / (sampling_rate * self.window_power * segments as f64);
        for (m, p) in self.psd.iter_mut().enumerate() {
            let one_sided = if m == 0 || m == nyquist { 1.0 } else { 2.0 };
            *p *= one_sided * norm;
        }
        Ok(())
    }

    /// The Welch PSD of `profile` sampled at `spacing` [m].
    pub fn psd(&mut self, profile: &[f64], spacing: f64) -> Result<Psd> {
        self.accumulate(profile, spacing)?;
        let dk = 1.0 / (self.segment as f64 * spacing);
        Ok(Psd {
            wavenumber: (0..self.psd.len()).map(|m| m as f64 * dk).collect(),
            density: self.psd.clone(),
            segments: self.segments(),
        })
    }

    /// Profile dimension from the log-log slope of the Welch PSD over the fit band:
    /// D_profile = (5 - beta)/2 with beta = -slope (seed section 2.1.4).
    pub fn dimension(&mut self, profile: &[f64], spacing: f64) -> Result<DimensionEstimate> {
        self.accumulate(profile, spacing)?;
        let dk = 1.0 / (self.segment as f64 * spacing);
        let top = fit_top_bin(self.segment, self.options.fit_max_fraction);
        self.log_k.clear();
        self.log_p.clear();
        for m in self.options.fit_min_bin..=top {
            if self.psd[m] > 0.0 {
                self.log_k.push((m as f64 * dk).ln());
                self.log_p.push(self.psd[m].ln());
            }
        }
        let line = linear_fit(&self.log_k, &self.log_p)?;
        let beta = -line.slope;
        Ok(DimensionEstimate {
            dimension: 0.5 * (5.0 - beta),
            slope: line.slope,
            r_squared: line.r_squared,
            fit_points: self.log_k.len(),
        })
    }
}

/// Highest fitted bin: `fraction` of the Nyquist bin, strictly below it.
fn fit_top_bin(segment: usize, fraction: f64) -> usize {
    let nyquist = segment / 2;
    ((fraction * nyquist as f64).floor() as usize).min(nyquist - 1)
}

/// Welch PSD of a profile (allocates an estimator; reuse [`PsdEstimator`] in loops).
pub fn welch_psd(profile: &[f64], spacing: f64, options: &PsdOptions) -> Result<Psd> {
    PsdEstimator::new(profile.len(), *options)?.psd(profile, spacing)
}

/// Profile fractal dimension by the Welch PSD slope (allocates; reuse [`PsdEstimator`] in loops).
pub fn psd_dimension(
    profile: &[f64],
    spacing: f64,
    options: &PsdOptions,
) -> Result<DimensionEstimate> {
    PsdEstimator::new(profile.len(), *options)?.dimension(profile, spacing)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parseval_white_noise_density_integrates_to_variance() {
        // A sum of sines: the PSD integral equals the variance (one-sided density).
        let n = 1024;
        let spacing = 1e-4;
        let profile: Vec<f64> = (0..n)
            .map(|j| {
                let x = j as f64;
                (std::f64::consts::TAU * 16.0 * x / 256.0).sin()
                    + 0.5 * (std::f64::consts::TAU * 40.0 * x / 256.0).cos()
            })
            .collect();
        let options = PsdOptions {
            segment_points: Some(256),
            ..Default::default()
        };
        let psd = welch_psd(&profile, spacing, &options).unwrap();
        let dk = psd.wavenumber[1];
        let integral: f64 = psd.density.iter().sum::<f64>() * dk;
        let variance = 0.5 + 0.125;
        assert!((integral - variance).abs() < 1e-3 * variance, "{integral}");
        // the peak sits at bin 16 of a 256-point segment
        let peak = (0..psd.density.len())
            .max_by(|a, b| psd.density[*a].total_cmp(&psd.density[*b]))
            .unwrap();
        assert_eq!(peak, 16);
        assert!((psd.wavenumber[16] - 16.0 / (256.0 * spacing)).abs() < 1e-9);
    }

    #[test]
    fn refuses_bad_options() {
        let p = vec![0.0; 64];
        let o = PsdOptions {
            segment_points: Some(128),
            ..Default::default()
        };
        assert!(psd_dimension(&p, 1.0, &o).is_err());
        let o = PsdOptions {
            overlap_fraction: 1.0,
            ..Default::default()
        };
        assert!(psd_dimension(&p, 1.0, &o).is_err());
        let e = psd_dimension(&vec![1.0; 64], -1.0, &PsdOptions::default()).unwrap_err();
        assert!(e.to_string().contains("spacing"), "{e}");
    }
}
