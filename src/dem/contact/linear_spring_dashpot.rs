//! The linear spring-dashpot contact law (Cundall & Strack 1979): constant normal and
//! tangential stiffnesses k_n, k_t [N/m] with viscous dashpots, and the same tangential
//! history and Coulomb cap as every law ([`super::evaluate`]).
//!
//! The normal damping comes from the restitution e of the damped harmonic oscillator
//! m* x'' + gamma_n x' + k_n x = 0 (the LIGGGHTS user documentation's `model hooke/stiffness`):
//! gamma_n = -2 beta sqrt(k_n m*), beta = ln e / sqrt(ln^2 e + pi^2) (so the damping ratio is
//! zeta = -beta and e = exp(-pi zeta / sqrt(1 - zeta^2)) exactly for a free binary impact),
//! and gamma_t = -2 beta sqrt(k_t m*). Its contact duration is half the damped period,
//! t_c = pi / sqrt(k_n/m* - (gamma_n / (2 m*))^2), independent of the impact speed.
//!
//! In a scene: `[dem] contact_model = "linear-spring-dashpot"`, `normal_stiffness` and
//! optionally `tangential_stiffness` (default 2/7 of the normal one).

use super::ContactLaw;
use crate::dem::material::PairCoefficients;
use crate::Result;

/// The linear spring-dashpot law with its two stiffnesses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSpringDashpot {
    /// Normal stiffness k_n [N/m], > 0.
    pub normal_stiffness: f64,
    /// Tangential stiffness k_t [N/m], > 0.
    pub tangential_stiffness: f64,
}

impl ContactLaw for LinearSpringDashpot {
    #[inline(always)]
    fn stiffness_and_damping(
        &self,
        pair: &PairCoefficients,
        _delta: f64,
        _effective_radius: f64,
        effective_mass: f64,
    ) -> (f64, f64, f64, f64) {
        let (normal_stiffness, tangential_stiffness) =
            (self.normal_stiffness, self.tangential_stiffness);
        // damped linear oscillator: e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = -beta,
        // gamma = 2 zeta sqrt(k m*)
        let gn = -2.0 * pair.beta * (normal_stiffness * effective_mass).sqrt();
        let gt = -2.0 * pair.beta * (tangential_stiffness * effective_mass).sqrt();
        (normal_stiffness, gn, tangential_stiffness, gt)
    }

    #[inline(always)]
    fn damping_integral(
        &self,
        pair: &PairCoefficients,
        delta: f64,
        _effective_radius: f64,
        effective_mass: f64,
    ) -> f64 {
        // constant gamma_n: G = gamma_n delta
        let gamma = -2.0 * pair.beta * (self.normal_stiffness * effective_mass).sqrt();
        gamma * delta
    }

    fn normal_energy(&self, _pair: &PairCoefficients, delta: f64, _effective_radius: f64) -> f64 {
        // (1/2) k_n delta^2
        0.5 * self.normal_stiffness * delta * delta
    }

    fn contact_time(
        &self,
        pair: &PairCoefficients,
        _effective_radius: f64,
        effective_mass: f64,
        _impact_speed: f64,
    ) -> f64 {
        // t_c = pi / sqrt(k_n/m* - (gamma_n/(2 m*))^2), half the damped period (Cundall &
        // Strack 1979; LIGGGHTS user documentation, pair gran hooke)
        let gamma = -2.0 * pair.beta * (self.normal_stiffness * effective_mass).sqrt();
        let decay = gamma / (2.0 * effective_mass);
        std::f64::consts::PI / (self.normal_stiffness / effective_mass - decay * decay).sqrt()
    }

    fn contact_time_name(&self) -> &'static str {
        "T_contact (linear spring-dashpot)"
    }

    fn validate(&self) -> Result<()> {
        crate::error::require_positive("dem.normal_stiffness", self.normal_stiffness)?;
        crate::error::require_positive("dem.tangential_stiffness", self.tangential_stiffness)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::material::{Interaction, Material};

    /// t_c = pi sqrt(m*/k_n) / sqrt(1 - beta^2): the closed form of the damped oscillator.
    #[test]
    fn contact_time_is_half_the_damped_period() {
        let m = Material::new(2500.0, 1e7, 0.25).unwrap();
        let p = PairCoefficients::new(&m, &m, &Interaction::new(0.5, 0.3, 0.0).unwrap());
        let law = LinearSpringDashpot {
            normal_stiffness: 200.0,
            tangential_stiffness: 150.0,
        };
        let mass = 1e-6;
        let want = std::f64::consts::PI * (mass / 200.0f64).sqrt() / (1.0 - p.beta * p.beta).sqrt();
        let got = law.contact_time(&p, 1e-3, mass, 0.0);
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
    }
}
