//! Free resolved spheres without contacts: Newton's laws with the IB hydrodynamic force,
//! explicit in time. The force takes the interior fluid's inertia from the field (Kempe &
//! Froehlich 2012, see [`super::forces`]); with it a free sphere is stable down to a density
//! ratio of 0.7 in proppant's tests (neutrally buoyant spheres included), where Uhlmann's
//! (2005) rigid-body approximation of it was stable only above about 1.2. A free sphere below [`MIN_DENSITY_RATIO`] is refused by [`check_density_ratio`],
//! here and in the DEM-coupled step of `with_dem`.

use super::coupling::{IbCoupling, ParticleView};
use crate::correlations::sphere_volume;
use crate::fluid::FluidSolver;
use crate::{Error, Result};

/// Smallest particle-to-fluid density ratio rho_p / rho_f of a free sphere. Measured with
/// the tests below (a 0.5 mm sphere at 8 cells per diameter in a triply periodic 3 d cube,
/// solid fraction 1.9 %, released at rest in a 0.01 m/s stream, 500 steps): stable at 0.7 and
/// above (the slip decays to under 1 % of the stream, the transverse velocity stays ~1e-8 m/s),
/// unstable at 0.6 (a sign-alternating transverse mode grows ~1.2x per step: the fluid's added
/// mass, taken explicitly, outweighs the sphere). The limit keeps a margin above 0.7 since
/// the added mass grows with confinement. Kempe & Froehlich (2012) report 0.3 for their
/// scheme, whose particle update sits inside the Runge-Kutta stages; going lower needs the
/// added mass taken implicitly (e.g. Schwarz, Kempe & Froehlich 2015, J. Comput. Phys. 281).
/// Below it the step is refused.
pub const MIN_DENSITY_RATIO: f64 = 0.75;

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
            "a density ratio >= {MIN_DENSITY_RATIO} for a free resolved sphere (the lowest the \
             explicit interior-momentum scheme is tested stable at, Kempe & Froehlich 2012); fix \
             the sphere (fixed = true) or raise its density"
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
    use crate::fluid::{Boundaries, Grid, MeanVelocityForcing, Numerics, ViscousScheme};

    /// Steps of the start-up transient after an impulsive release, left out of the
    /// monotonicity checks.
    const START_UP: usize = 5;

    /// A 0.5 mm sphere at 8 cells per diameter in a triply periodic 3 d cube of the seed's
    /// Table 4.5 fluid (rho_f 1000, mu 0.003), its bulk velocity held at `stream` along x
    /// (mean-velocity forcing), the fluid starting at `stream`, the sphere at rest at
    /// `velocity`, `steps` steps of the explicit viscous bound: the sphere's velocity after
    /// every step.
    fn free_sphere_history(
        density: f64,
        stream: f64,
        velocity: [f64; 3],
        gravity: [f64; 3],
        steps: usize,
    ) -> Vec<[f64; 3]> {
        let (d, n) = (5e-4, 24);
        let h = d / 8.0;
        let grid = Grid::new(n, n, n, h, [0.0; 3]).unwrap();
        let mut fluid =
            FluidSolver::new(grid, Boundaries::triply_periodic(), 1000.0, 3e-3).unwrap();
        fluid
            .set_numerics(Numerics {
                viscous_scheme: ViscousScheme::Explicit,
                check_direct_solve: false,
                ..*fluid.numerics()
            })
            .unwrap();
        fluid
            .set_mean_velocity_forcing(Some(MeanVelocityForcing {
                axis: 0,
                target: stream,
            }))
            .unwrap();
        fluid.set_velocity(|axis, _| if axis == 0 { stream } else { 0.0 });
        let mut ib = IbCoupling::new(&fluid);
        ib.gravity = gravity;
        let e = fluid.grid().extent();
        let mut spheres = [FreeSphere {
            // off the grid's symmetry points by a fraction of a cell
            position: [
                0.5 * e[0] + 0.13 * h,
                0.5 * e[1] - 0.21 * h,
                0.5 * e[2] + 0.07 * h,
            ],
            velocity,
            angular_velocity: [0.0; 3],
            radius: 0.5 * d,
            density,
        }];
        let mut buffers = FreeSphereBuffers::default();
        // the explicit viscous bound h^2 / (16 nu) with a 5 % margin
        let dt = 0.95 * h * h / (16.0 * 3e-6);
        // (a failed step, e.g. the CFL refusal of a growing oscillation, ends the history)
        (0..steps)
            .map_while(|_| {
                step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt)
                    .ok()
                    .map(|_| spheres[0].velocity)
            })
            .collect()
    }

    #[test]
    fn a_neutrally_buoyant_or_light_sphere_nudged_in_still_fluid_comes_to_rest() {
        // 1e-3 m/s along z with gravity on: the weight and buoyancy cancel at ratio 1, and at
        // 0.75 the sphere rises. After the start-up (the impulsive start of the fluid around
        // it; measured at ratio 1: 2.6e-4, 4.8e-4, 3.96e-4, 3.98e-4 m/s over the first four
        // steps, then a steady decay) no step may amplify the motion; the rigid-body
        // approximation of the interior's inertia multiplies it by about rho_f / rho_p.
        let history = free_sphere_history(1000.0, 0.0, [0.0, 0.0, 1e-3], [0.0, 0.0, -9.81], 150);
        assert_eq!(history.len(), 150, "a step failed");
        let speed = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        for pair in history[START_UP..].windows(2) {
            assert!(
                speed(&pair[1]) <= speed(&pair[0]) * (1.0 + 1e-9),
                "{pair:?}"
            );
        }
        let last = speed(history.last().unwrap());
        assert!(last < 0.1e-3, "ratio 1: {last:e} m/s after 150 steps");
        // ratio 0.75 from rest: rises (the whole periodic box accelerates with it: no fluid
        // weight holds it back) without oscillating
        let history = free_sphere_history(750.0, 0.0, [0.0; 3], [0.0, 0.0, -9.81], 150);
        assert_eq!(history.len(), 150, "a step failed");
        for pair in history[START_UP..].windows(2) {
            assert!(pair[1][2] >= pair[0][2] - 1e-12, "{pair:?}");
            assert!(pair[1][2].is_finite() && pair[1][2] < 0.1, "{pair:?}");
        }
    }

    #[test]
    fn a_free_sphere_at_density_ratios_one_and_three_quarters_takes_up_a_uniform_stream() {
        // Released at rest in a stream of 0.01 m/s: the slip decays without growing
        // oscillation and the sphere ends at the stream's speed (the box is periodic: the
        // whole content moves at the bulk velocity once the sphere has caught up).
        let stream = 0.01;
        for density in [1000.0, 750.0] {
            let history = free_sphere_history(density, stream, [0.0; 3], [0.0; 3], 500);
            assert_eq!(
                history.len(),
                500,
                "ratio {}: a step failed",
                density / 1000.0
            );
            let slip: Vec<f64> = history.iter().map(|v| stream - v[0]).collect();
            // after the start-up, as above (ratio 1: slip 2.5e-3, 3.9e-3, 4.3e-3, 3.6e-3,
            // 3.6e-3 m/s, then a steady decay to 8e-5 m/s at step 500)
            for (k, pair) in slip[START_UP..].windows(2).enumerate() {
                assert!(
                    pair[1] <= pair[0] + 1e-6 * stream,
                    "ratio {}: step {k}: {pair:?}",
                    density / 1000.0
                );
            }
            let last = *slip.last().unwrap();
            assert!(
                last.abs() < 0.02 * stream,
                "ratio {}: slip {last:e} m/s",
                density / 1000.0
            );
            for v in &history {
                assert!(
                    v[1].abs() < 1e-3 * stream && v[2].abs() < 1e-3 * stream,
                    "{v:?}"
                );
            }
        }
    }

    #[test]
    fn density_ratio_below_the_limit_is_refused_with_the_limit_named() {
        assert!(check_density_ratio("sphere.density", 750.0, 1000.0).is_ok());
        assert!(check_density_ratio("sphere.density", 1000.0, 1000.0).is_ok());
        assert!(check_density_ratio("sphere.density", 2600.0, 1000.0).is_ok());
        for rho in [740.0, 500.0, 0.0, f64::NAN] {
            let err = check_density_ratio("sphere.density", rho, 1000.0)
                .expect_err("below 0.75")
                .to_string();
            assert!(err.contains("sphere.density"), "{err}");
            assert!(err.contains(">= 0.75"), "{err}");
        }
    }
}
