//! Fluid-particle interaction forces of the two coupling forms (seed section 3.1.3):
//! "Model A" (Set II of Zhou et al. 2010; eqs 3.18, 3.20, 3.22) and "Model B"
//! (Set III; eqs 3.19, 3.21, 3.23). Buoyancy enters exactly once in each:
//! in Model A through the pressure-gradient force -V_p grad p (the fluid's
//! hydrostatic gradient is rho_f g), in Model B explicitly as -rho_f V_p g.

use super::drag::SuspensionDragLaw;
use crate::correlations::sphere_volume;
use serde::{Deserialize, Serialize};

/// The coupling form ("Model A" / "Model B" in CFDEMcoupling).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CouplingModel {
    /// Eqs 3.18, 3.20, 3.22: drag + pressure-gradient + viscous force on the particle;
    /// the fluid multiplies grad p and div tau by alpha_f.
    ModelA,
    /// Eqs 3.19, 3.21, 3.23: drag / alpha_f and buoyancy on the particle.
    ModelB,
}

impl CouplingModel {
    /// Short name used in benchmark case labels: `model-a`, `model-b`.
    pub fn label(&self) -> &'static str {
        match self {
            CouplingModel::ModelA => "model-a",
            CouplingModel::ModelB => "model-b",
        }
    }
}

/// Fluid properties the forces need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidProperties {
    /// rho_f [kg/m^3].
    pub density: f64,
    /// mu [Pa s].
    pub viscosity: f64,
    /// g [m/s^2].
    pub gravity: [f64; 3],
}

/// The fluid as one particle sees it (cell fields interpolated to the particle).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FluidAtParticle {
    /// Interstitial fluid velocity u [m/s].
    pub velocity: [f64; 3],
    /// grad p [Pa/m] (Model A only).
    pub pressure_gradient: [f64; 3],
    /// div tau = mu laplacian(u) [N/m^3] (Model A only), with the sign of eq 3.18
    /// (+alpha_f div tau on the fluid). Deviation from the printed eq 3.20: the seed writes
    /// f_div_tau = -V_p (div tau), Zhou et al.'s (2010) convention where tau has the opposite
    /// sign; with eq 3.18's sign the force consistent with momentum conservation is
    /// +V_p div tau, which is what CFDEM's `viscForce` applies (-V_p divTau with
    /// divTau = -mu lap u).
    pub viscous_term: [f64; 3],
    /// alpha_f at the particle.
    pub void_fraction: f64,
}

/// The interaction of one particle with the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ParticleForce {
    /// f_p-f: the total fluid force on the particle [N] (eq 3.20 or 3.21).
    pub on_particle: [f64; 3],
    /// The part of f_p-f the fluid receives explicitly (with the opposite sign)
    /// through its momentum source: f_drag (Model A, eq 3.22) or
    /// f_drag / alpha_f - rho_f V_p g (Model B, eq 3.23). In Model A the rest,
    /// -V_p (grad p + ... ), returns to the fluid through alpha_f in eq 3.18.
    pub explicit_reaction: [f64; 3],
    /// beta [kg/s]: the drag's coefficient of the slip, f_drag = beta (u_f - v_p)
    /// (Model A: the law's coefficient, eq 3.10 or 3.12; Model B: that over alpha_f).
    pub drag_coefficient: f64,
}

/// The fluid force on a sphere of radius `radius` moving at `velocity`.
pub fn particle_force(
    model: CouplingModel,
    law: SuspensionDragLaw,
    fluid: &FluidProperties,
    radius: f64,
    velocity: [f64; 3],
    at: &FluidAtParticle,
) -> ParticleForce {
    let d = 2.0 * radius;
    let volume = sphere_volume(radius);
    let slip = [
        at.velocity[0] - velocity[0],
        at.velocity[1] - velocity[1],
        at.velocity[2] - velocity[2],
    ];
    let slip_speed = (slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]).sqrt();
    let k = law.coefficient(
        d,
        at.void_fraction,
        slip_speed,
        fluid.density,
        fluid.viscosity,
    );
    let mut out = ParticleForce::default();
    match model {
        CouplingModel::ModelA => {
            for c in 0..3 {
                let drag = k * slip[c]; // f_drag (eq 3.10 or 3.12)
                                        // f = f_drag + f_grad_p + f_div_tau, f_grad_p = -V_p grad p   (eq 3.20)
                                        // f_div_tau = +V_p mu lap(u): see the sign note on `FluidAtParticle::viscous_term`.
                out.on_particle[c] =
                    drag - volume * at.pressure_gradient[c] + volume * at.viscous_term[c];
                out.explicit_reaction[c] = drag; // eq 3.22
            }
            out.drag_coefficient = k;
        }
        CouplingModel::ModelB => {
            // CFDEM divides the drag coefficient by the void fraction (clamped as the law clamps it).
            let eps = clamped_void_fraction(law, at.void_fraction);
            for c in 0..3 {
                let drag = k / eps * slip[c];
                let buoyancy = -fluid.density * volume * fluid.gravity[c];
                out.on_particle[c] = drag + buoyancy; // eq 3.21
                out.explicit_reaction[c] = drag + buoyancy; // eq 3.23
            }
            out.drag_coefficient = k / eps;
        }
    }
    out
}

/// alpha_f as the drag law clamps it (CFDEM), used for Model B's 1/alpha_f.
pub fn clamped_void_fraction(law: SuspensionDragLaw, void_fraction: f64) -> f64 {
    void_fraction.clamp(law.min_void_fraction(), 1.0)
}

/// Model A's implicit reaction on the fluid per cell [N/m^3]: eq 3.18 writes
/// -alpha_f grad p + alpha_f div tau = (-grad p + div tau) + (1 - alpha_f)(grad p - div tau);
/// the second term is the reaction to the particles' -V_p grad p + V_p div tau
/// when those are interpolated with the void-fraction kernel. Used to check
/// momentum balance; the fluid applies it itself through alpha_f.
pub fn model_a_implicit_reaction(
    void_fraction: f64,
    pressure_gradient: [f64; 3],
    viscous_term: [f64; 3],
) -> [f64; 3] {
    let solid = 1.0 - void_fraction;
    [
        solid * (pressure_gradient[0] - viscous_term[0]),
        solid * (pressure_gradient[1] - viscous_term[1]),
        solid * (pressure_gradient[2] - viscous_term[2]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLUID: FluidProperties = FluidProperties {
        density: 1000.0,
        viscosity: 3e-3,
        gravity: [0.0, 0.0, -9.81],
    };

    #[test]
    fn buoyancy_enters_exactly_once() {
        let r = 2.5e-4;
        let v = sphere_volume(r);
        // quiescent hydrostatic fluid: grad p = rho_f g
        let at = FluidAtParticle {
            velocity: [0.0; 3],
            pressure_gradient: [0.0, 0.0, FLUID.density * FLUID.gravity[2]],
            viscous_term: [0.0; 3],
            void_fraction: 1.0,
        };
        for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
            for law in [
                SuspensionDragLaw::DiFelice,
                SuspensionDragLaw::KochHill,
                SuspensionDragLaw::Beetstra,
            ] {
                let f = particle_force(model, law, &FLUID, r, [0.0; 3], &at);
                let buoyancy = FLUID.density * v * 9.81;
                assert!(
                    (f.on_particle[2] - buoyancy).abs() < 1e-12 * buoyancy,
                    "{model:?}"
                );
                assert_eq!(f.on_particle[0], 0.0);
            }
        }
    }

    #[test]
    fn model_b_divides_drag_by_the_void_fraction() {
        let r = 2.5e-4;
        let at = FluidAtParticle {
            velocity: [0.01, 0.0, 0.0],
            void_fraction: 0.7,
            ..Default::default()
        };
        let no_g = FluidProperties {
            gravity: [0.0; 3],
            ..FLUID
        };
        let a = particle_force(
            CouplingModel::ModelA,
            SuspensionDragLaw::DiFelice,
            &no_g,
            r,
            [0.0; 3],
            &at,
        );
        let b = particle_force(
            CouplingModel::ModelB,
            SuspensionDragLaw::DiFelice,
            &no_g,
            r,
            [0.0; 3],
            &at,
        );
        assert!((b.on_particle[0] * 0.7 - a.on_particle[0]).abs() < 1e-15);
        assert!(a.on_particle[0] > 0.0);
        assert_eq!(a.explicit_reaction, a.on_particle);
    }

    #[test]
    fn model_a_pressure_and_viscous_forces_balance_their_implicit_reaction() {
        let r = 2.5e-4;
        let v = sphere_volume(r);
        let gp = [3.0, -2.0, 1.0];
        let visc = [0.5, 0.25, -1.0];
        let at = FluidAtParticle {
            pressure_gradient: gp,
            viscous_term: visc,
            void_fraction: 0.8,
            ..Default::default()
        };
        let f = particle_force(
            CouplingModel::ModelA,
            SuspensionDragLaw::DiFelice,
            &FLUID,
            r,
            [0.0; 3],
            &at,
        );
        // one cell of volume V_c holding the particle: (1 - alpha_f) V_c = V_p
        let cell_volume = v / 0.2;
        let implicit = model_a_implicit_reaction(0.8, gp, visc);
        for c in 0..3 {
            let non_drag = f.on_particle[c] - f.explicit_reaction[c];
            assert!((non_drag + implicit[c] * cell_volume).abs() < 1e-12 * v * 3.0);
        }
    }
}
