//! Least-squares fits: straight lines (front height against time, the log-log slopes of
//! the fractal-dimension estimators, observed orders of convergence) and polynomials (seed
//! eq 5.5, particle count = A x^2 + B x + C, fitted by least squares). Both solve the
//! overdetermined system with faer's Householder QR.

use crate::{Error, Result};
use faer::prelude::SolveLstsq;
use faer::Mat;

/// A least-squares straight line y = intercept + slope x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearFit {
    pub slope: f64,
    pub intercept: f64,
    /// Coefficient of determination R^2 (1 for a perfect fit, also when y is constant).
    pub r_squared: f64,
    /// Standard error of the slope, sqrt(SS_res/(n-2)/S_xx); 0 for n = 2.
    pub slope_standard_error: f64,
}

impl LinearFit {
    /// Value of the line at `x`.
    pub fn evaluate(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// A least-squares polynomial y = sum_k coefficients[k] x^k (ascending powers).
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialFit {
    pub coefficients: Vec<f64>,
    /// Coefficient of determination R^2.
    pub r_squared: f64,
}

impl PolynomialFit {
    /// Value of the polynomial at `x` (Horner).
    pub fn evaluate(&self, x: f64) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * x + c)
    }
}

fn check_samples(x: &[f64], y: &[f64], minimum: usize) -> Result<()> {
    if x.len() != y.len() {
        return Err(Error::invalid(
            "y",
            format!("{} samples", y.len()),
            format!("as many samples as x ({})", x.len()),
        ));
    }
    if x.len() < minimum {
        return Err(Error::invalid(
            "x",
            format!("{} samples", x.len()),
            format!(">= {minimum} samples"),
        ));
    }
    if let Some(bad) = x.iter().chain(y).find(|v| !v.is_finite()) {
        return Err(Error::invalid("samples", bad, "finite values"));
    }
    Ok(())
}

fn r_squared(y: &[f64], residual_sum_of_squares: f64) -> f64 {
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let total: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    if total == 0.0 {
        if residual_sum_of_squares <= f64::EPSILON * y.iter().map(|v| v * v).sum::<f64>() {
            1.0
        } else {
            0.0
        }
    } else {
        1.0 - residual_sum_of_squares / total
    }
}

/// Least-squares straight line through (x, y); needs >= 2 samples with distinct x. Solved
/// by QR on the design matrix [1, x - mean(x)] (centred, so its columns are orthogonal).
pub fn linear_fit(x: &[f64], y: &[f64]) -> Result<LinearFit> {
    check_samples(x, y, 2)?;
    let n = x.len() as f64;
    let mean_x = x.iter().sum::<f64>() / n;
    let s_xx: f64 = x.iter().map(|xi| (xi - mean_x).powi(2)).sum();
    if s_xx <= 0.0 {
        return Err(Error::invalid(
            "x",
            "all samples equal",
            "at least two distinct x values",
        ));
    }
    let design = Mat::from_fn(x.len(), 2, |i, k| if k == 0 { 1.0 } else { x[i] - mean_x });
    let rhs = Mat::from_fn(y.len(), 1, |i, _| y[i]);
    let solution = design.qr().solve_lstsq(&rhs);
    let slope = solution[(1, 0)];
    let intercept = solution[(0, 0)] - slope * mean_x;
    let residual: f64 = x
        .iter()
        .zip(y)
        .map(|(xi, yi)| (yi - intercept - slope * xi).powi(2))
        .sum();
    let slope_standard_error = if x.len() > 2 {
        (residual / (n - 2.0) / s_xx).sqrt()
    } else {
        0.0
    };
    Ok(LinearFit {
        slope,
        intercept,
        r_squared: r_squared(y, residual),
        slope_standard_error,
    })
}

/// Least-squares polynomial of `degree` through (x, y) (seed eq 5.5 is degree 2). Solved by
/// QR on the Vandermonde matrix of the centred and scaled abscissa t = (x - m)/s (its
/// singular values refuse a rank-deficient one), then expanded back to powers of x. Needs
/// more samples than the degree and enough distinct x.
pub fn polynomial_fit(x: &[f64], y: &[f64], degree: usize) -> Result<PolynomialFit> {
    check_samples(x, y, degree + 1)?;
    let n = x.len();
    let (min, max) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let centre = 0.5 * (min + max);
    let scale = if max > min { 0.5 * (max - min) } else { 1.0 };
    let vandermonde = Mat::from_fn(n, degree + 1, |i, k| {
        ((x[i] - centre) / scale).powi(k as i32)
    });
    let rhs = Mat::from_fn(n, 1, |i, _| y[i]);
    let singular = vandermonde
        .singular_values()
        .map_err(|detail| Error::Numerical {
            context: "polynomial least squares".into(),
            detail: format!("{detail:?}"),
        })?;
    let largest = singular.iter().copied().fold(0.0, f64::max);
    let smallest = singular.iter().copied().fold(f64::INFINITY, f64::min);
    if smallest.is_nan() || smallest <= 1e-12 * largest {
        return Err(Error::invalid(
            "x",
            "too few distinct abscissae",
            format!(
                "at least {} distinct x values for degree {degree}",
                degree + 1
            ),
        ));
    }
    let scaled = vandermonde.qr().solve_lstsq(&rhs);
    let scaled = scaled.col_as_slice(0);
    let residual: f64 = (0..n)
        .map(|i| {
            let fitted: f64 = (0..=degree).map(|k| vandermonde[(i, k)] * scaled[k]).sum();
            (fitted - y[i]).powi(2)
        })
        .sum();
    // Expand sum_k c_k ((x - m)/s)^k into powers of x.
    let mut coefficients = vec![0.0; degree + 1];
    for (k, c) in scaled.iter().enumerate() {
        let factor = c / scale.powi(k as i32);
        let mut binomial = 1.0;
        for (j, coefficient) in coefficients.iter_mut().enumerate().take(k + 1) {
            // binom(k, j) x^j (-m)^(k-j)
            *coefficient += factor * binomial * (-centre).powi((k - j) as i32);
            binomial = binomial * (k - j) as f64 / (j + 1) as f64;
        }
    }
    Ok(PolynomialFit {
        coefficients,
        r_squared: r_squared(y, residual),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_through_exact_points() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 3.0, 5.0, 7.0];
        let fit = linear_fit(&x, &y).unwrap();
        assert!((fit.slope - 2.0).abs() < 1e-14);
        assert!((fit.intercept - 1.0).abs() < 1e-14);
        assert!((fit.r_squared - 1.0).abs() < 1e-14);
        assert!(fit.slope_standard_error < 1e-14);
    }

    #[test]
    fn line_hand_computed_with_scatter() {
        // x = 0,1,2; y = 0,2,1: slope = S_xy/S_xx = 1/2, intercept = 1 - 0.5 = 0.5,
        // residuals -0.5, 1, -0.5 -> SS_res = 1.5, SS_tot = 2 -> R^2 = 0.25; se = sqrt(1.5/1/2).
        let fit = linear_fit(&[0.0, 1.0, 2.0], &[0.0, 2.0, 1.0]).unwrap();
        assert!((fit.slope - 0.5).abs() < 1e-14);
        assert!((fit.intercept - 0.5).abs() < 1e-14);
        assert!((fit.r_squared - 0.25).abs() < 1e-14);
        assert!((fit.slope_standard_error - 0.75f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn quadratic_recovered_exactly_far_from_the_origin() {
        // Particle count = A x^2 + B x + C over x in [100, 101] (ill-conditioned unscaled).
        let (a, b, c) = (-3.0, 650.0, 2000.0);
        let x: Vec<f64> = (0..11).map(|i| 100.0 + 0.1 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|x| a * x * x + b * x + c).collect();
        let fit = polynomial_fit(&x, &y, 2).unwrap();
        for (got, want) in fit.coefficients.iter().zip([c, b, a]) {
            assert!(
                (got - want).abs() < 1e-6 * want.abs(),
                "{:?}",
                fit.coefficients
            );
        }
        assert!((fit.evaluate(100.55) - (a * 100.55f64.powi(2) + b * 100.55 + c)).abs() < 1e-6);
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
    }

    #[test]
    fn quadratic_least_squares_hand_case() {
        // Fitting a line (degree 1) to y = x^2 on x = -1, 0, 1 gives y = 2/3 (slope 0).
        let fit = polynomial_fit(&[-1.0, 0.0, 1.0], &[1.0, 0.0, 1.0], 1).unwrap();
        assert!((fit.coefficients[0] - 2.0 / 3.0).abs() < 1e-14);
        assert!(fit.coefficients[1].abs() < 1e-14);
        assert!(fit.r_squared.abs() < 1e-12);
    }

    #[test]
    fn refuses_degenerate_input() {
        assert!(linear_fit(&[1.0], &[1.0]).is_err());
        assert!(linear_fit(&[1.0, 1.0], &[1.0, 2.0]).is_err());
        assert!(linear_fit(&[1.0, 2.0], &[1.0]).is_err());
        assert!(linear_fit(&[1.0, f64::NAN], &[1.0, 2.0]).is_err());
        assert!(polynomial_fit(&[0.0, 1.0], &[0.0, 1.0], 2).is_err());
        assert!(polynomial_fit(&[0.0, 0.0, 1.0], &[0.0, 0.0, 1.0], 2).is_err());
    }
}
