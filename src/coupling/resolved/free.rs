//! Free resolved spheres without contacts: Newton's laws with the IB hydrodynamic force
//! (explicit in time; Uhlmann 2005 shows the explicit internal-fluid treatment is
//! stable for density ratios above about 1.2, which the proppant cases, 2.6, satisfy).

use super::coupling::{IbCoupling, ParticleView};
use crate::correlations::sphere_volume;
use crate::fluid::FluidSolver;
use crate::{Error, Result};

/// One free sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSphere {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub angular_velocity: [f64; 3],
    pub radius: f64,
    /// Particle density [kg/m^3].
    pub density: f64,
}

/// Buffers for [`step_free_spheres`].
#[derive(Debug, Clone, Default)]
pub struct FreeSphereBuffers {
    position: Vec<[f64; 3]>,
    velocity: Vec<[f64; 3]>,
    angular_velocity: Vec<[f64; 3]>,
    radius: Vec<f64>,
}

/// One coupled step: the IB step with the current sphere states, then
/// m du/dt = F_h + F_buoy + m g (eq 3.34 for F_buoy, gravity from `ib.gravity`),
/// I domega/dt = T_h, x += u dt (symplectic Euler).
pub fn step_free_spheres(
    fluid: &mut FluidSolver,
    ib: &mut IbCoupling,
    spheres: &mut [FreeSphere],
    buffers: &mut FreeSphereBuffers,
    dt: f64,
) -> Result<()> {
    buffers.position.clear();
    buffers.velocity.clear();
    buffers.angular_velocity.clear();
    buffers.radius.clear();
    for s in spheres.iter() {
        if !(s.density.is_finite() && s.density > 0.0) {
            return Err(Error::invalid(
                "sphere.density",
                s.density,
                "a finite value > 0 kg/m^3",
            ));
        }
        buffers.position.push(s.position);
        buffers.velocity.push(s.velocity);
        buffers.angular_velocity.push(s.angular_velocity);
        buffers.radius.push(s.radius);
    }
    ib.step(
        fluid,
        dt,
        ParticleView {
            position: &buffers.position,
            velocity: &buffers.velocity,
            angular_velocity: &buffers.angular_velocity,
            radius: &buffers.radius,
        },
    )?;
    let g = ib.gravity;
    for (s, d) in spheres.iter_mut().zip(&ib.diagnostics) {
        let mass = s.density * sphere_volume(s.radius);
        let inertia = 0.4 * mass * s.radius * s.radius;
        for (k, gravity) in g.iter().enumerate() {
            // Newton's second law with hydrodynamic force, buoyancy (eq 3.34) and weight.
            let force = d.force[k] + d.buoyancy[k] + mass * gravity;
            s.velocity[k] += dt * force / mass;
            s.angular_velocity[k] += dt * d.torque[k] / inertia;
            s.position[k] += dt * s.velocity[k];
        }
    }
    Ok(())
}
