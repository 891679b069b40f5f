//! DEM time scales (seed eqs 3.5, 3.6) and the time-step guard.

use super::material::Material;

/// Rayleigh wave time T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766) [s] (seed eq 3.6,
/// with G = E / (2 (1 + nu))).
pub fn rayleigh_time(radius: f64, material: &Material) -> f64 {
    std::f64::consts::PI * radius * (material.density / material.shear_modulus()).sqrt()
        / (0.1631 * material.poisson_ratio + 0.8766)
}

/// Hertz contact duration T_H = 2.8683 (m*^2 / (r* u E*^2))^(1/5) [s] (seed eq 3.5), for
/// effective mass m*, effective radius r*, effective modulus E* = Y* and impact speed u.
pub fn hertz_time(
    effective_mass: f64,
    effective_radius: f64,
    youngs_effective: f64,
    impact_speed: f64,
) -> f64 {
    2.8683
        * (effective_mass * effective_mass
            / (effective_radius * impact_speed * youngs_effective * youngs_effective))
            .powf(0.2)
}

/// The two time scales of a system and the largest allowed step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepLimits {
    /// Smallest Rayleigh time over all particles [s].
    pub rayleigh: f64,
    /// Smallest impact duration of the contact law over particle pairs and particle-wall
    /// contacts [s]: the Hertz time at the characteristic impact speed for Hertz-Mindlin
    /// (infinite when nothing moves), the damped half-period for the linear spring-dashpot.
    pub hertz: f64,
    /// The impact speed used for `hertz` [m/s].
    pub impact_speed: f64,
    /// The contact-damping bound of the present contacts [s]: the damping scheme's
    /// stability interval over the largest damping rate a particle sees from all its
    /// contacts (infinite without contacts; see `DemSystem::contact_damping_rate`).
    pub damping: f64,
    /// min(rayleigh_fraction T_R, hertz_fraction T_H) [s]: a fixed step above it is refused.
    pub max_dt: f64,
}

impl TimeStepLimits {
    /// The step the guard sets in auto mode of a DEM-only run: min(max_dt, damping) [s] (the
    /// coupled refit uses max_dt alone, see `refit_time_step_for_coupling`). The damping bound
    /// is a conservative estimate (a Gershgorin bound, 1.3-1.7 x below the step at which the
    /// stability benchmark's jammed packing turns unstable), so it shortens auto steps but
    /// a fixed step above it is only recorded (`DemSystem::damping_exceedances`), not refused.
    pub fn auto_dt(&self) -> f64 {
        self.max_dt.min(self.damping)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header of reference-data/hertz_mindlin_liggghts_example_computed.csv:
    /// E = 1e7, nu = 0.25, rho = 2500, r = 1.5 mm -> T_Rayleigh = 0.00012842 s.
    #[test]
    fn rayleigh_time_matches_liggghts_example() {
        let m = Material::new(2500.0, 1e7, 0.25).unwrap();
        let t = rayleigh_time(1.5e-3, &m);
        assert!((t - 0.00012842).abs() / 0.00012842 < 1e-4, "{t}");
    }

    /// LIGGGHTS' T_Hertz in the same header uses the full mass, R = r/2, v = 2 v_max = 2 m/s:
    /// 0.000355783 s.
    #[test]
    fn hertz_time_matches_liggghts_example() {
        let r = 1.5e-3;
        let mass = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let y = 1.0 / (2.0 * (1.0 - 0.25 * 0.25) / 1e7);
        // LIGGGHTS' constant is 2.87; eq 3.5 has 2.8683
        let t = hertz_time(mass, r / 2.0, y, 2.0) * 2.87 / 2.8683;
        assert!((t - 0.000355783).abs() / 0.000355783 < 1e-5, "{t}");
    }
}
