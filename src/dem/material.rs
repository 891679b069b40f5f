//! Materials and the per-pair interaction coefficients derived from them: the effective
//! moduli of Hertz-Mindlin contact and the damping parameter from the coefficient of
//! restitution (the definitions of the LIGGGHTS user documentation, `pair_style gran`).

use crate::{Error, Result};

/// Elastic and inertial properties of one solid material (particle or wall).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Density [kg/m^3].
    pub density: f64,
    /// Young's modulus E [Pa].
    pub youngs_modulus: f64,
    /// Poisson's ratio nu [-].
    pub poisson_ratio: f64,
}

impl Material {
    /// A material with checked values: density > 0, E > 0, -1 < nu < 0.5.
    pub fn new(density: f64, youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        crate::error::require_positive("material.density", density)?;
        crate::error::require_positive("material.youngs_modulus", youngs_modulus)?;
        if !(poisson_ratio.is_finite() && poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(Error::invalid(
                "material.poisson_ratio",
                poisson_ratio,
                "(-1, 0.5)",
            ));
        }
        Ok(Self {
            density,
            youngs_modulus,
            poisson_ratio,
        })
    }

    /// Shear modulus G = E / (2 (1 + nu)) [Pa] (isotropic elasticity).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// What happens between two materials in contact: restitution, friction, rolling friction.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interaction {
    /// Coefficient of restitution e, LIGGGHTS range 0.05 < e <= 1.
    pub restitution: f64,
    /// Coulomb friction coefficient mu >= 0.
    pub friction: f64,
    /// Rolling friction coefficient mu_r >= 0 (used only with rolling resistance on).
    pub rolling_friction: f64,
}

impl Interaction {
    pub fn new(restitution: f64, friction: f64, rolling_friction: f64) -> Result<Self> {
        if !(restitution.is_finite() && restitution > 0.05 && restitution <= 1.0) {
            return Err(Error::invalid(
                "interaction.restitution",
                restitution,
                "(0.05, 1] (the LIGGGHTS 3.8 range)",
            ));
        }
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(Error::invalid("interaction.friction", friction, "[0, inf)"));
        }
        if !(rolling_friction.is_finite() && rolling_friction >= 0.0) {
            return Err(Error::invalid(
                "interaction.rolling_friction",
                rolling_friction,
                "[0, inf)",
            ));
        }
        Ok(Self {
            restitution,
            friction,
            rolling_friction,
        })
    }
}

/// Coefficients of one material pair, precomputed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairCoefficients {
    /// Y* = 1/((1-nu1^2)/E1 + (1-nu2^2)/E2) [Pa] (Hertz contact of two elastic spheres).
    pub youngs_effective: f64,
    /// G* = 1/(2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2) [Pa] (Mindlin 1949).
    pub shear_effective: f64,
    /// beta = ln e / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992; LIGGGHTS user documentation), <= 0.
    pub beta: f64,
    pub friction: f64,
    pub rolling_friction: f64,
    pub restitution: f64,
    /// -2 sqrt(5/6) beta sqrt(2 Y*) [Pa^(1/2)]: gamma_n = this x (m* sqrt(R* delta))^(1/2),
    /// the Hertz gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) with S_n = 2 Y* sqrt(R* delta).
    pub hertz_normal_damping_factor: f64,
    /// -2 sqrt(5/6) beta sqrt(8 G*) [Pa^(1/2)]: gamma_t likewise with S_t = 8 G* sqrt(R* delta).
    pub hertz_tangential_damping_factor: f64,
}

impl PairCoefficients {
    pub fn new(a: &Material, b: &Material, interaction: &Interaction) -> Self {
        let (e1, n1, e2, n2) = (
            a.youngs_modulus,
            a.poisson_ratio,
            b.youngs_modulus,
            b.poisson_ratio,
        );
        let youngs_effective = 1.0 / ((1.0 - n1 * n1) / e1 + (1.0 - n2 * n2) / e2);
        let shear_effective =
            1.0 / (2.0 * (2.0 - n1) * (1.0 + n1) / e1 + 2.0 * (2.0 - n2) * (1.0 + n2) / e2);
        let log_e = interaction.restitution.ln();
        let beta = log_e / (log_e * log_e + std::f64::consts::PI * std::f64::consts::PI).sqrt();
        // Hertz damping gamma = -2 sqrt(5/6) beta sqrt(S m*) (LIGGGHTS user documentation)
        let damping = -2.0 * (5.0f64 / 6.0).sqrt() * beta;
        Self {
            youngs_effective,
            shear_effective,
            beta,
            friction: interaction.friction,
            rolling_friction: interaction.rolling_friction,
            restitution: interaction.restitution,
            hertz_normal_damping_factor: damping * (2.0 * youngs_effective).sqrt(),
            hertz_tangential_damping_factor: damping * (8.0 * shear_effective).sqrt(),
        }
    }
}

/// All materials of a system and the symmetric table of their pair coefficients.
#[derive(Debug, Clone)]
pub struct MaterialTable {
    materials: Vec<Material>,
    interactions: Vec<Interaction>,
    pairs: Vec<PairCoefficients>,
}

impl MaterialTable {
    /// One material interacting with itself (and with walls of the same material).
    pub fn single(material: Material, interaction: Interaction) -> Self {
        let mut t = Self {
            materials: Vec::new(),
            interactions: Vec::new(),
            pairs: Vec::new(),
        };
        t.materials.push(material);
        t.interactions.push(interaction);
        t.rebuild();
        t
    }

    /// Add a material; its interaction with every existing material (and itself)
    /// is `interaction` until set otherwise with [`Self::set_interaction`]. Returns its id.
    pub fn add(&mut self, material: Material, interaction: Interaction) -> Result<u16> {
        if self.materials.len() >= u16::MAX as usize {
            return Err(Error::invalid(
                "materials.count",
                self.materials.len(),
                "< 65535",
            ));
        }
        let n_old = self.materials.len();
        let n = n_old + 1;
        let mut inter = vec![interaction; n * n];
        for a in 0..n_old {
            for b in 0..n_old {
                inter[a * n + b] = self.interactions[a * n_old + b];
            }
        }
        self.materials.push(material);
        self.interactions = inter;
        self.rebuild();
        Ok(n_old as u16)
    }

    /// Set the interaction of materials `a` and `b` (both orders).
    pub fn set_interaction(&mut self, a: u16, b: u16, interaction: Interaction) -> Result<()> {
        let n = self.materials.len();
        for (name, m) in [("material a", a), ("material b", b)] {
            if m as usize >= n {
                return Err(Error::invalid(name, m, format!("0..{n}")));
            }
        }
        self.interactions[a as usize * n + b as usize] = interaction;
        self.interactions[b as usize * n + a as usize] = interaction;
        self.rebuild();
        Ok(())
    }

    fn rebuild(&mut self) {
        let n = self.materials.len();
        self.pairs = (0..n * n)
            .map(|k| {
                PairCoefficients::new(
                    &self.materials[k / n],
                    &self.materials[k % n],
                    &self.interactions[k],
                )
            })
            .collect();
    }

    pub fn len(&self) -> usize {
        self.materials.len()
    }

    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }

    pub fn material(&self, id: u16) -> Option<&Material> {
        self.materials.get(id as usize)
    }

    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// Coefficients of the pair (a, b); ids must be valid (checked on insertion).
    #[inline(always)]
    pub fn pair(&self, a: u16, b: u16) -> &PairCoefficients {
        &self.pairs[a as usize * self.materials.len() + b as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The computed LIGGGHTS example in reference-data/hertz_mindlin_liggghts_example_computed.csv.
    #[test]
    fn effective_moduli_match_liggghts_example() {
        let m = Material::new(2500.0, 1e7, 0.25).unwrap();
        let p = PairCoefficients::new(&m, &m, &Interaction::new(0.9, 0.5, 0.0).unwrap());
        assert!((p.youngs_effective - 5.33333e6).abs() / 5.33333e6 < 1e-5);
        assert!((p.shear_effective - 1.14286e6).abs() / 1.14286e6 < 1e-5);
        assert!((p.beta + 0.0335184).abs() / 0.0335184 < 1e-5);
    }

    #[test]
    fn bad_inputs_are_refused_by_name() {
        let e = Interaction::new(0.01, 0.5, 0.0).unwrap_err();
        assert!(e.to_string().contains("restitution"));
        assert!(Material::new(2600.0, 5e6, 0.6).is_err());
        assert!(Material::new(-1.0, 5e6, 0.3).is_err());
    }
}
