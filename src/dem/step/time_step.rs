//! The time-step guard: the Rayleigh and Hertz time scales of the current state (seed
//! eqs 3.5, 3.6) and the largest allowed step; in auto mode it sets the step.

use crate::dem::parameters::TimeStep;
use crate::dem::particles::ParticleInit;
use crate::dem::state::DemSystem;
use crate::dem::timestep::{hertz_time, rayleigh_time, TimeStepLimits};
use crate::dem::vec3::dot;
use crate::{Error, Result};

impl DemSystem {
    /// The Rayleigh and Hertz time scales of the current state and the largest allowed dt.
    pub fn time_step_limits(&self) -> TimeStepLimits {
        // particles present, plus the smallest particle each insertion region will add
        let extended;
        let p = if self.factories.is_empty() {
            &self.particles
        } else {
            let mut q = self.particles.clone_shape();
            for f in &self.factories {
                if let Some(m) = self.materials.material(f.material) {
                    q.push_sphere(
                        &ParticleInit::at(f.lo, f.radius_range[0], f.material)
                            .with_velocity(f.velocity),
                        m.density,
                    );
                }
            }
            extended = q;
            &extended
        };
        let mut rayleigh = f64::INFINITY;
        let mut v_max2: f64 = 0.0;
        for i in 0..p.len() {
            let m = self
                .materials
                .material(p.material[i])
                .expect("checked on insertion");
            rayleigh = rayleigh.min(rayleigh_time(p.radius[i], m));
            let v = p.velocity[i];
            v_max2 = v_max2.max(dot(v, v));
        }
        for w in &self.walls {
            v_max2 = v_max2.max(dot(w.velocity, w.velocity));
        }
        let impact_speed = self.params.impact_speed.max(2.0 * v_max2.sqrt());
        let mut hertz = f64::INFINITY;
        if impact_speed > 0.0 {
            // the smallest Hertz time comes from the smallest particle of each material
            let mut smallest: Vec<Option<usize>> = vec![None; self.materials.len()];
            for i in 0..p.len() {
                let s = &mut smallest[p.material[i] as usize];
                if s.is_none_or(|k| p.radius[i] < p.radius[k]) {
                    *s = Some(i);
                }
            }
            for (mat, s) in smallest.iter().enumerate() {
                let Some(i) = *s else { continue };
                let (r, m) = (p.radius[i], p.mass[i]);
                for (other, s_other) in smallest.iter().enumerate() {
                    if s_other.is_some() {
                        let y = self
                            .materials
                            .pair(mat as u16, other as u16)
                            .youngs_effective;
                        hertz = hertz.min(hertz_time(m / 2.0, r / 2.0, y, impact_speed));
                    }
                }
                for w in &self.walls {
                    let y = self.materials.pair(mat as u16, w.material).youngs_effective;
                    hertz = hertz.min(hertz_time(m, r, y, impact_speed));
                }
            }
        }
        let max_dt =
            (self.params.rayleigh_fraction * rayleigh).min(self.params.hertz_fraction * hertz);
        TimeStepLimits {
            rayleigh,
            hertz,
            impact_speed,
            max_dt,
        }
    }

    /// Apply the guard: record the limits (in auto mode they set [`DemSystem::dt`]); in
    /// fixed mode refuse a step above the limit.
    pub fn check_time_step(&mut self) -> Result<()> {
        let limits = self.time_step_limits();
        self.limits = Some(limits);
        match self.params.time_step {
            TimeStep::Auto => {
                if !limits.max_dt.is_finite() {
                    return Err(Error::invalid(
                        "dem.time_step = auto",
                        "no particles",
                        "at least one particle to derive the Rayleigh time from",
                    ));
                }
            }
            TimeStep::Fixed(dt) => {
                if dt > limits.max_dt {
                    return Err(Error::invalid(
                        "dem.time_step",
                        format!("{dt:e} s"),
                        format!(
                            "<= {:e} s = min({} x T_Rayleigh = {} x {:e} s, {} x T_Hertz = {} x {:e} s at impact speed {:e} m/s)",
                            limits.max_dt,
                            self.params.rayleigh_fraction,
                            self.params.rayleigh_fraction,
                            limits.rayleigh,
                            self.params.hertz_fraction,
                            self.params.hertz_fraction,
                            limits.hertz,
                            limits.impact_speed
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}
