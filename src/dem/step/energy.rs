//! Energy diagnostics: the kinetic energy of the particles and the elastic energy stored
//! in the contacts.

use crate::dem::contact::ContactLaw;
use crate::dem::state::DemSystem;
use crate::dem::vec3::{dot, sub};
use crate::dem::walls::ContactSet;

impl DemSystem {
    /// Elastic energy stored in the particle-particle and particle-wall contacts at the
    /// current positions [J]: the normal spring's energy of the contact law
    /// ([`crate::dem::contact::ContactLaw::normal_energy`]) plus (1/2) k_t |xi|^2 of the
    /// tangential springs.
    pub fn elastic_energy(&self) -> f64 {
        let p = &self.particles;
        let model = self.params.contact_model;
        let energy = |pair: &crate::dem::PairCoefficients,
                      overlap: f64,
                      r_eff: f64,
                      m_eff: f64,
                      xi: [f64; 3]| {
            if overlap <= 0.0 {
                return 0.0;
            }
            let (_, _, kt, _) = model.stiffness_and_damping(pair, overlap, r_eff, m_eff);
            let normal = model.normal_energy(pair, overlap, r_eff);
            normal + 0.5 * kt * dot(xi, xi)
        };
        let nl = &self.neighbors;
        let mut total = 0.0;
        for i in 0..p.len().min(nl.start.len().saturating_sub(1)) {
            for k in nl.range(i) {
                let e = &nl.entries[k];
                let j = e.partner as usize;
                let d = sub(
                    sub(p.position[i], p.position[j]),
                    nl.shifts[e.shift as usize],
                );
                let overlap = p.radius[i] + p.radius[j] - dot(d, d).sqrt();
                let r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                let m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                let pair = self.materials.pair(p.material[i], p.material[j]);
                total += energy(pair, overlap, r_eff, m_eff, nl.history[k]);
            }
        }
        let mut set = ContactSet::default();
        for (w, list) in self.walls.iter().zip(&self.wall_lists) {
            for (k, entry) in list.entries.iter().enumerate() {
                let i = entry.particle as usize;
                w.contacts(p.position[i], p.radius[i], &mut set);
                let pair = self.materials.pair(p.material[i], w.material);
                for (c, sc) in set.as_slice().iter().enumerate() {
                    let xi = if c < (entry.count as usize).min(list.capacity) {
                        list.slots[k * list.capacity + c].history
                    } else {
                        [0.0; 3]
                    };
                    total += energy(pair, p.radius[i] - sc.distance, p.radius[i], p.mass[i], xi);
                }
            }
        }
        total
    }

    /// Total kinetic energy (translational + rotational) [J].
    pub fn kinetic_energy(&self) -> f64 {
        self.particles.kinetic_energy_translational() + self.particles.kinetic_energy_rotational()
    }
}
