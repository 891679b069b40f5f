//! The Hertz-Mindlin contact law with tangential history: the normal spring of Hertz'
//! elastic contact, the tangential spring of Mindlin (1949), both stiffening with the
//! contact radius sqrt(R* delta), and viscous damping set from the coefficient of
//! restitution as in Tsuji, Tanaka & Ishida (1992) with the coefficients of the LIGGGHTS
//! user documentation (`pair_style gran model hertz tangential history`).
//!
//! With Y* and G* the effective Young's and shear moduli ([`PairCoefficients`]):
//! S_n = 2 Y* sqrt(R* delta), S_t = 8 G* sqrt(R* delta), k_n = 4/3 Y* sqrt(R* delta),
//! k_t = S_t, gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), gamma_t = -2 sqrt(5/6) beta
//! sqrt(S_t m*), beta = ln e / sqrt(ln^2 e + pi^2). Its contact duration is the Hertz
//! time (seed eq 3.5).

use super::ContactLaw;
use crate::dem::material::PairCoefficients;
use crate::dem::timestep::hertz_time;
use crate::Result;

/// sqrt(5/6), the factor of the Hertz damping coefficient gamma = -2 sqrt(5/6) beta sqrt(S m*).
const SQRT_FIVE_OVER_SIX: f64 = 0.912_870_929_175_276_9;

/// The Hertz-Mindlin law (no parameters of its own: everything comes from the materials).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HertzMindlin;

impl ContactLaw for HertzMindlin {
    #[inline(always)]
    fn stiffness_and_damping(
        &self,
        pair: &PairCoefficients,
        delta: f64,
        effective_radius: f64,
        effective_mass: f64,
    ) -> (f64, f64, f64, f64) {
        // S_n = 2 Y* sqrt(R* d), S_t = 8 G* sqrt(R* d), k_n = 4/3 Y* sqrt(R* d) (Hertz; Mindlin 1949)
        let sqrt_rd = (effective_radius * delta).sqrt();
        let st = 8.0 * pair.shear_effective * sqrt_rd;
        let kn = 4.0 / 3.0 * pair.youngs_effective * sqrt_rd;
        // gamma = -2 sqrt(5/6) beta sqrt(S m*) (>= 0 since beta <= 0), with the constant
        // part of sqrt(S) taken out: one root serves both gamma_n and gamma_t
        let root = (sqrt_rd * effective_mass).sqrt();
        let gn = pair.hertz_normal_damping_factor * root;
        let gt = pair.hertz_tangential_damping_factor * root;
        (kn, gn, st, gt)
    }

    #[inline(always)]
    fn damping_integral(
        &self,
        pair: &PairCoefficients,
        delta: f64,
        effective_radius: f64,
        effective_mass: f64,
    ) -> f64 {
        // gamma_n = C delta^(1/4), C = 2 sqrt(5/6) (-beta) sqrt(2 Y* m*) R*^(1/4)
        // => G = 4/5 gamma_n(delta) delta
        let gamma = -2.0
            * SQRT_FIVE_OVER_SIX
            * pair.beta
            * (2.0 * pair.youngs_effective * (effective_radius * delta).sqrt() * effective_mass)
                .sqrt();
        0.8 * gamma * delta
    }

    fn normal_energy(&self, pair: &PairCoefficients, delta: f64, effective_radius: f64) -> f64 {
        // (8/15) Y* sqrt(R*) delta^(5/2), the integral of k_n delta = (4/3) Y* sqrt(R* delta) delta
        8.0 / 15.0 * pair.youngs_effective * effective_radius.sqrt() * delta.powf(2.5)
    }

    fn contact_time(
        &self,
        pair: &PairCoefficients,
        effective_radius: f64,
        effective_mass: f64,
        impact_speed: f64,
    ) -> f64 {
        // T_Hertz = 2.8683 (m*^2 / (r* u E*^2))^(1/5) (seed eq 3.5): infinite at u = 0
        hertz_time(
            effective_mass,
            effective_radius,
            pair.youngs_effective,
            impact_speed,
        )
    }

    fn contact_time_name(&self) -> &'static str {
        "T_Hertz"
    }

    fn validate(&self) -> Result<()> {
        Ok(())
    }
}
