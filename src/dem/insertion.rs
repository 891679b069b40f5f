//! Insertion regions ("factories"): spheres placed at random in a box, without overlap
//! with particles or walls, at a rate, until the region holds a target volume fraction.
//! This file holds the region and its random draws; the insertion stage that places
//! the spheres is `dem::step::insertion` (it runs after every step).

use super::material::MaterialTable;
use super::particles::Particles;
use crate::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An insertion region.
#[derive(Debug, Clone)]
pub struct Factory {
    /// Lower corner of the region [m].
    pub lo: [f64; 3],
    /// Upper corner [m].
    pub hi: [f64; 3],
    /// Radii drawn uniformly from [min, max] [m].
    pub radius_range: [f64; 2],
    pub material: u16,
    /// Velocity of inserted particles [m/s].
    pub velocity: [f64; 3],
    /// Stop inserting when the solid volume fraction of the region reaches this.
    pub target_volume_fraction: f64,
    /// Particles per second.
    pub rate: f64,
    /// Random placements tried per particle before giving up for this step.
    pub attempts: usize,
    /// Particles inserted so far.
    pub inserted: u64,
    pending: f64,
    rng: ChaCha8Rng,
}

impl Factory {
    /// A factory with a seeded random generator (reproducible).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        lo: [f64; 3],
        hi: [f64; 3],
        radius_range: [f64; 2],
        material: u16,
        velocity: [f64; 3],
        target_volume_fraction: f64,
        rate: f64,
        seed: u64,
    ) -> Self {
        Self {
            lo,
            hi,
            radius_range,
            material,
            velocity,
            target_volume_fraction,
            rate,
            attempts: 200,
            inserted: 0,
            pending: 0.0,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    pub(crate) fn validate(&self, materials: &MaterialTable) -> Result<()> {
        for d in 0..3 {
            if !(self.lo[d].is_finite() && self.hi[d].is_finite() && self.hi[d] > self.lo[d]) {
                return Err(Error::invalid(
                    format!("factory region axis {d}"),
                    format!("[{}, {}]", self.lo[d], self.hi[d]),
                    "finite with lo < hi",
                ));
            }
        }
        let [rmin, rmax] = self.radius_range;
        if !(rmin.is_finite() && rmin > 0.0 && rmax >= rmin && rmax.is_finite()) {
            return Err(Error::invalid(
                "factory.radius_range",
                format!("[{rmin}, {rmax}]"),
                "0 < min <= max, finite",
            ));
        }
        for d in 0..3 {
            if 2.0 * rmax > self.hi[d] - self.lo[d] {
                return Err(Error::invalid(
                    format!("factory region size along axis {d}"),
                    self.hi[d] - self.lo[d],
                    format!(">= the largest diameter {}", 2.0 * rmax),
                ));
            }
        }
        if !(self.target_volume_fraction > 0.0 && self.target_volume_fraction < 0.64) {
            return Err(Error::invalid(
                "factory.target_volume_fraction",
                self.target_volume_fraction,
                "(0, 0.64) (random close packing)",
            ));
        }
        crate::error::require_positive("factory.rate", self.rate)?;
        if materials.material(self.material).is_none() {
            return Err(Error::invalid(
                "factory.material",
                self.material,
                format!("0..{}", materials.len()),
            ));
        }
        Ok(())
    }

    /// Solid volume fraction of the region (particles counted by centre).
    pub fn volume_fraction(&self, p: &Particles) -> f64 {
        let region_volume = self.region_volume();
        let solid: f64 = (0..p.len())
            .filter(|&i| {
                (0..3).all(|d| p.position[i][d] >= self.lo[d] && p.position[i][d] <= self.hi[d])
            })
            .map(|i| 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3))
            .sum();
        solid / region_volume
    }

    /// Volume of the region [m^3].
    pub fn region_volume(&self) -> f64 {
        (0..3).map(|d| self.hi[d] - self.lo[d]).product()
    }

    /// The whole number of particles due after a step of `dt` (the fraction is carried
    /// over to the next step).
    pub(in crate::dem) fn take_due(&mut self, dt: f64) -> u64 {
        self.pending += self.rate * dt;
        let count = self.pending.floor() as u64;
        if count > 0 {
            self.pending -= count as f64;
        }
        count
    }

    /// A radius drawn uniformly from `radius_range`.
    pub(in crate::dem) fn draw_radius(&mut self) -> f64 {
        let [rmin, rmax] = self.radius_range;
        if rmax > rmin {
            self.rng.gen_range(rmin..=rmax)
        } else {
            rmin
        }
    }

    /// A centre drawn uniformly where a sphere of `radius` lies inside the region.
    pub(in crate::dem) fn draw_position(&mut self, radius: f64) -> [f64; 3] {
        [0, 1, 2].map(|d| {
            self.rng
                .gen_range(self.lo[d] + radius..=self.hi[d] - radius)
        })
    }
}
