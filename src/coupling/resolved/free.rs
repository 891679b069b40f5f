//! Free resolved spheres without contacts: Newton's laws with the IB hydrodynamic force
//! (explicit in time; Uhlmann 2005 shows the explicit internal-fluid treatment is
//! stable for density ratios above about 1.2, which the proppant cases, 2.6, satisfy; a
//! free sphere below [`MIN_DENSITY_RATIO`] is refused by [`check_density_ratio`], here and
//! in the DEM-coupled step of `with_dem`).

use super::coupling::{IbCoupling, ParticleView};
use crate::correlations::sphere_volume;
use crate::fluid::FluidSolver;
use crate::{Error, Result};

/// Smallest particle-to-fluid density ratio rho_p / rho_f of a free sphere: the explicit
/// treatment of the fluid inside the sphere is stable above about 1.2 (Uhlmann 2005,
/// J. Comput. Phys. 209, section 4.2); below it the step is refused.
pub const MIN_DENSITY_RATIO: f64 = 1.2;

/// Refuse a free sphere whose density ratio rho_p / rho_f is below [`MIN_DENSITY_RATIO`]
/// (or not finite), naming `field`, the ratio and the limit.
pub fn check_density_ratio(field: &str, particle_density: f64, fluid_density: f64) -> Result<()> {
    let ratio = particle_density / fluid_density;
    if ratio.is_finite() && ratio >= MIN_DENSITY_RATIO {
        return Ok(());
    }
    Err(Error::invalid(
        field,
        format!("{particle_density} kg/m^3 (density ratio rho_p/rho_f = {ratio:.4})"),
        format!(
            "a density ratio >= {MIN_DENSITY_RATIO} for a free resolved sphere (the explicit \
             internal-fluid treatment is unstable below it, Uhlmann 2005); fix the sphere \
             (fixed = true) or raise its density"
        ),
    ))
}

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
        check_density_ratio("sphere.density", s.density, fluid.density())?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_ratio_below_the_limit_is_refused_with_the_limit_named() {
        assert!(check_density_ratio("sphere.density", 1200.0, 1000.0).is_ok());
        assert!(check_density_ratio("sphere.density", 2600.0, 1000.0).is_ok());
        for rho in [1190.0, 1000.0, 500.0, f64::NAN] {
            let err = check_density_ratio("sphere.density", rho, 1000.0)
                .expect_err("below 1.2")
                .to_string();
            assert!(err.contains("sphere.density"), "{err}");
            assert!(err.contains(">= 1.2"), "{err}");
        }
    }
}
