//! Fault stage: the overlap checks at the start of a run and on insertion, and the scan
//! for the first non-finite position, velocity or force after a suspicious step.

use crate::dem::state::DemSystem;
use crate::dem::vec3::{dot, sub};
use crate::dem::walls::ContactSet;
use crate::{Error, Result};
use rayon::prelude::*;

impl DemSystem {
    pub(super) fn check_initial_overlaps(&self) -> Result<()> {
        let p = &self.particles;
        let limit = self.params.max_initial_overlap;
        for i in 0..p.len() {
            for k in self.neighbors.range(i) {
                let e = &self.neighbors.entries[k];
                let j = e.partner as usize;
                let d = sub(
                    sub(p.position[i], p.position[j]),
                    self.neighbors.shifts[e.shift as usize],
                );
                let overlap = p.radius[i] + p.radius[j] - dot(d, d).sqrt();
                let r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                if overlap > limit * r_eff {
                    return Err(Error::invalid(
                        format!("initial overlap of particles id {} and id {}", p.id[i], p.id[j]),
                        format!("{overlap:e} m"),
                        format!(
                            "<= dem.max_initial_overlap x R* = {limit} x {r_eff:e} m (move them apart or raise max_initial_overlap)"
                        ),
                    ));
                }
            }
        }
        let mut set = ContactSet::default();
        for w in &self.walls {
            for i in 0..p.len() {
                w.contacts(p.position[i], p.radius[i], &mut set);
                for c in set.as_slice() {
                    let overlap = p.radius[i] - c.distance;
                    if overlap > limit * p.radius[i] {
                        return Err(Error::invalid(
                            format!("initial overlap of particle id {} with a wall", p.id[i]),
                            format!("{overlap:e} m"),
                            format!(
                                "<= dem.max_initial_overlap x r = {limit} x {:e} m",
                                p.radius[i]
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    pub(in crate::dem) fn check_new_particle_overlap(&self, i: usize) -> Result<()> {
        let p = &self.particles;
        let limit = self.params.max_initial_overlap;
        for j in 0..p.len() {
            if j == i {
                continue;
            }
            let mut d = sub(p.position[i], p.position[j]);
            let ext = self.domain.extent();
            for (a, da) in d.iter_mut().enumerate() {
                if self.domain.is_periodic(a) {
                    *da -= ext[a] * (*da / ext[a]).round();
                }
            }
            let overlap = p.radius[i] + p.radius[j] - dot(d, d).sqrt();
            let r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
            if overlap > limit * r_eff {
                return Err(Error::invalid(
                    format!("overlap of new particle id {} with id {}", p.id[i], p.id[j]),
                    format!("{overlap:e} m"),
                    format!("<= dem.max_initial_overlap x R* = {limit} x {r_eff:e} m"),
                ));
            }
        }
        Ok(())
    }

    /// Stop on the first non-finite position, velocity, angular velocity, force or torque.
    pub(super) fn check_faults(&self) -> Result<()> {
        let p = &self.particles;
        let bad = |v: &[f64; 3]| !(v[0].is_finite() && v[1].is_finite() && v[2].is_finite());
        let first = (0..p.len()).into_par_iter().find_first(|&i| {
            bad(&p.position[i])
                || bad(&p.velocity[i])
                || bad(&p.angular_velocity[i])
                || bad(&p.force[i])
                || bad(&p.torque[i])
        });
        if let Some(i) = first {
            let (quantity, value) = [
                ("force", p.force[i]),
                ("torque", p.torque[i]),
                ("position", p.position[i]),
                ("velocity", p.velocity[i]),
                ("angular velocity", p.angular_velocity[i]),
            ]
            .into_iter()
            .find(|(_, v)| bad(v))
            .expect("found above");
            return Err(Error::Fault(format!(
                "non-finite {quantity} {value:?} of particle id {} (index {i}) in step {} (t = {:e} s)",
                p.id[i], self.step_count + 1, self.time
            )));
        }
        Ok(())
    }
}
