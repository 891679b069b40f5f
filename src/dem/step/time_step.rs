//! The time-step guard: the Rayleigh and Hertz time scales of the current state (seed
//! eqs 3.5, 3.6) and the largest allowed step; in auto mode it sets the step.

use crate::dem::contact::ContactLaw;
use crate::dem::parameters::TimeStep;
use crate::dem::particles::ParticleInit;
use crate::dem::state::DemSystem;
use crate::dem::timestep::{rayleigh_time, TimeStepLimits};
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
        // the contact law's duration of a binary impact (T_Hertz for Hertz-Mindlin, infinite
        // when nothing moves; the damped half-period for the linear spring-dashpot); the
        // smallest comes from the smallest particle of each material
        let law = self.params.contact_model;
        let mut hertz = f64::INFINITY;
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
                    // two equal spheres: R* = r/2, m* = m/2
                    let pair = self.materials.pair(mat as u16, other as u16);
                    hertz = hertz.min(law.contact_time(pair, r / 2.0, m / 2.0, impact_speed));
                }
            }
            for w in &self.walls {
                // a wall: R* = r, m* = m
                let pair = self.materials.pair(mat as u16, w.material);
                hertz = hertz.min(law.contact_time(pair, r, m, impact_speed));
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
                            "<= {:e} s = min({} x T_Rayleigh = {} x {:e} s, {} x {} = {} x {:e} s at impact speed {:e} m/s)",
                            limits.max_dt,
                            self.params.rayleigh_fraction,
                            self.params.rayleigh_fraction,
                            limits.rayleigh,
                            self.params.hertz_fraction,
                            self.params.contact_model.contact_time_name(),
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
