//! Insertion stage: after a step every insertion region ([`crate::dem::Factory`]) adds
//! its share of spheres where they overlap no particle and no wall.

use crate::dem::insertion::Factory;
use crate::dem::particles::ParticleInit;
use crate::dem::state::DemSystem;
use crate::dem::vec3::{dot, sub};
use crate::dem::walls::ContactSet;
use crate::Result;

impl DemSystem {
    pub(super) fn run_factories(&mut self) -> Result<()> {
        let mut factories = std::mem::take(&mut self.factories);
        let mut result = Ok(());
        for f in &mut factories {
            if let Err(e) = self.insert_from(f) {
                result = Err(e);
                break;
            }
        }
        self.factories = factories;
        result
    }

    /// Insert this step's share of `f` (called after each step).
    fn insert_from(&mut self, f: &mut Factory) -> Result<()> {
        let mut count = f.take_due(self.dt());
        if count == 0 {
            return Ok(());
        }
        let mut fraction = f.volume_fraction(&self.particles);
        let region_volume = f.region_volume();
        while count > 0 && fraction < f.target_volume_fraction {
            let radius = f.draw_radius();
            let mut placed = false;
            for _ in 0..f.attempts {
                let x = f.draw_position(radius);
                if self.is_free(x, radius) {
                    self.add_particle(
                        ParticleInit::at(x, radius, f.material).with_velocity(f.velocity),
                    )?;
                    f.inserted += 1;
                    fraction += 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / region_volume;
                    placed = true;
                    break;
                }
            }
            if !placed {
                break; // region too crowded this step; try again later
            }
            count -= 1;
        }
        Ok(())
    }

    /// No overlap with any particle (minimum image on periodic axes) or wall.
    fn is_free(&self, x: [f64; 3], radius: f64) -> bool {
        let p = &self.particles;
        let ext = self.domain.extent();
        for j in 0..p.len() {
            let mut d = sub(x, p.position[j]);
            for (a, da) in d.iter_mut().enumerate() {
                if self.domain.is_periodic(a) {
                    *da -= ext[a] * (*da / ext[a]).round();
                }
            }
            let reach = radius + p.radius[j];
            if dot(d, d) < reach * reach {
                return false;
            }
        }
        let mut set = ContactSet::default();
        for w in &self.walls {
            w.contacts(x, radius, &mut set);
            if set.len > 0 {
                return false;
            }
        }
        true
    }
}
