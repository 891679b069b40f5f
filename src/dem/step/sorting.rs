//! Spatial sort: every `sort_interval` steps the particles are renumbered in the order of
//! cells of the neighbour search's edge, so that a particle's partners sit near it in memory (the
//! pair pass reads each partner's position, velocity and spin; the gather reads each
//! pair's reaction). LAMMPS, and so LIGGGHTS, sort atoms by spatial bins every 1000 steps
//! by default (`atom_modify sort`). Ids go with their particles; the contact histories of
//! pairs and walls are carried over by the index map at the rebuild that follows.

use crate::dem::state::DemSystem;

/// Fewest particles for which the sort is done: below it the per-particle arrays (about
/// 0.3 kB per particle with the integration buffers) fit in a 1 MB L2 cache, so the order
/// does not matter and small systems keep their insertion order.
pub(crate) const SORT_MIN_PARTICLES: usize = 4096;

impl DemSystem {
    /// Whether this step is one of the spatial sort's (the step count before it is a
    /// positive multiple of the interval; stateless, so a restart sorts at the same steps).
    pub(super) fn sort_is_due(&self) -> bool {
        let interval = self.params.sort_interval;
        interval > 0
            && self.step_count > 0
            && self.step_count.is_multiple_of(interval)
            && self.particles.len() >= SORT_MIN_PARTICLES
    }

    /// Renumber the particles in the order of cells of edge 2 r_max + skin (the neighbour
    /// cells; x fastest, then y, then z; by index within a cell) over the particles'
    /// bounding box, computed from the positions alone (so a restarted run sorts alike);
    /// the next rebuild (which the caller runs at once) renumbers the lists by the index map.
    pub(super) fn sort_spatially(&mut self) {
        let n = self.particles.len();
        let p = &self.particles;
        let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
        let edge = 2.0 * r_max + self.neighbors.skin;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for x in &p.position {
            for d in 0..3 {
                lo[d] = lo[d].min(x[d]);
                hi[d] = hi[d].max(x[d]);
            }
        }
        if !(edge > 0.0 && (0..3).all(|d| lo[d].is_finite() && hi[d].is_finite())) {
            return; // a fault shows at the rebuild or the force pass
        }
        // at most ~n cells (a sparse system gets coarser cells)
        let mut cells = [1usize; 3];
        for d in 0..3 {
            cells[d] = (((hi[d] - lo[d]) / edge).floor() as usize + 1).clamp(1, n.max(1));
        }
        while cells[0] * cells[1] * cells[2] > 2 * n.max(1) {
            for c in &mut cells {
                *c = (*c).div_ceil(2);
            }
        }
        let cell_of = |x: &[f64; 3]| {
            let mut c = [0usize; 3];
            for d in 0..3 {
                let size = (hi[d] - lo[d]) / cells[d] as f64;
                let f = if size > 0.0 {
                    (x[d] - lo[d]) / size
                } else {
                    0.0
                };
                c[d] = (f as usize).min(cells[d] - 1);
            }
            c[0] + cells[0] * (c[1] + cells[1] * c[2])
        };
        let keys: Vec<usize> = p.position.iter().map(cell_of).collect();
        let mut start = vec![0usize; cells[0] * cells[1] * cells[2] + 1];
        for &k in &keys {
            start[k + 1] += 1;
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut order = vec![0u32; n];
        for (i, &k) in keys.iter().enumerate() {
            order[start[k]] = i as u32;
            start[k] += 1;
        }
        if order.iter().enumerate().all(|(k, &i)| k == i as usize) {
            return;
        }
        let mut map = vec![u32::MAX; n];
        for (new, &old) in order.iter().enumerate() {
            map[old as usize] = new as u32;
        }
        self.particles.permute(&order);
        for v in [
            &mut self.predicted_velocity,
            &mut self.predicted_angular_velocity,
            &mut self.previous_force,
            &mut self.previous_torque,
        ] {
            if v.len() == n {
                let old = std::mem::take(v);
                *v = order.iter().map(|&k| old[k as usize]).collect();
            }
        }
        self.compose_index_map(map);
        self.rebuild_pending = true;
        self.sorts += 1;
    }
}

#[cfg(test)]
mod tests {
    use crate::dem::*;

    /// 16^3 spheres on a compressed cubic lattice (1 % overlaps, periodic in x and y, a
    /// plane wall below), inserted in a shuffled order with small random velocities, after
    /// 60 steps: pair contacts across the periodic faces and wall contacts, all with
    /// tangential histories.
    fn shuffled_packing(sort_interval: u64) -> DemSystem {
        let (d, spacing, n_side) = (5e-4, 4.95e-4, 16usize);
        let mat = Material::new(2600.0, 5e6, 0.3).unwrap();
        let table = MaterialTable::single(mat, Interaction::new(0.5, 0.6, 0.0).unwrap());
        let side = n_side as f64 * spacing;
        let domain = Domain::new(
            [0.0; 3],
            [side, side, 2.0 * side],
            [Boundary::Periodic, Boundary::Periodic, Boundary::Reflect],
        )
        .unwrap();
        let params = DemParameters::default()
            .with_time_step(TimeStep::Fixed(1e-6))
            .with_sort_interval(sort_interval);
        let mut sys = DemSystem::new(table, domain, params).unwrap();
        sys.add_wall(Wall::new(
            WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap()),
            0,
        ))
        .unwrap();
        let count = n_side * n_side * n_side;
        // a full-period LCG order over the cells (odd increment, multiplier 1 mod 4)
        let mut cell = 7usize;
        let mut random = 12345u64;
        let mut next = || {
            random = random
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (random >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..count {
            cell = (cell * 4097 + 1013) % count;
            let (i, j, k) = (
                cell % n_side,
                (cell / n_side) % n_side,
                cell / (n_side * n_side),
            );
            let x = [
                (i as f64 + 0.5) * spacing,
                (j as f64 + 0.5) * spacing,
                0.5 * d - 0.005 * d + k as f64 * spacing,
            ];
            let v = [0.02 * next(), 0.02 * next(), 0.02 * next()];
            let w = [40.0 * next(), 40.0 * next(), 40.0 * next()];
            sys.add_particle(
                ParticleInit::at(x, 0.5 * d, 0)
                    .with_velocity(v)
                    .with_angular_velocity(w),
            )
            .unwrap();
        }
        sys
    }

    /// (id, position, velocity, angular velocity) of one particle.
    type Motion = (u64, [f64; 3], [f64; 3], [f64; 3]);

    /// Per-id motions, in id order.
    fn by_id(sys: &DemSystem) -> Vec<Motion> {
        let p = sys.particles();
        let mut v: Vec<_> = (0..p.len())
            .map(|i| (p.id[i], p.position[i], p.velocity[i], p.angular_velocity[i]))
            .collect();
        v.sort_by_key(|e| e.0);
        v
    }

    #[test]
    fn a_sorted_run_follows_the_unsorted_one_with_every_contact_history_carried() {
        let mut plain = shuffled_packing(0);
        let mut sorted = shuffled_packing(1000);
        plain.run(1000).unwrap();
        sorted.run(1000).unwrap();
        // before the sort the two are the same run, bit for bit
        assert_eq!(by_id(&plain), by_id(&sorted));
        // a grain inserted right before the sort (above the packing): the index map then
        // also covers a particle the last list did not have
        for sys in [&mut plain, &mut sorted] {
            let top = [3.1e-3, 4.2e-3, 1.2e-2];
            sys.add_particle(ParticleInit::at(top, 2.5e-4, 0)).unwrap();
        }
        let nl = sorted.neighbor_list();
        let periodic_touching = nl
            .entries
            .iter()
            .zip(&nl.history)
            .filter(|(e, h)| e.touching && e.shift != 0 && h.iter().any(|c| *c != 0.0))
            .count();
        assert!(periodic_touching > 50, "{periodic_touching}");
        let wall_history = sorted.wall_lists[0]
            .slots
            .iter()
            .filter(|s| s.history.iter().any(|c| *c != 0.0))
            .count();
        assert!(wall_history > 100, "{wall_history}");
        // the next step (step count 1000) sorts, then both run on
        plain.run(40).unwrap();
        sorted.run(40).unwrap();
        assert_eq!(sorted.sorts(), 1);
        let ids = &sorted.particles().id;
        let moved = ids
            .iter()
            .enumerate()
            .filter(|(k, &id)| id != *k as u64)
            .count();
        assert!(moved > ids.len() / 2, "{moved} of {} renumbered", ids.len());
        // the same physics: only the order of the sums differs (round-off), while a lost or
        // sign-flipped history would change a grain's spin by O(1) within these steps
        let (a, b) = (by_id(&plain), by_id(&sorted));
        let (mut dx, mut dv, mut dw) = (0.0f64, 0.0f64, 0.0f64);
        let (mut vmax, mut wmax) = (0.0f64, 0.0f64);
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(p.0, q.0);
            for c in 0..3 {
                dx = dx.max((p.1[c] - q.1[c]).abs());
                dv = dv.max((p.2[c] - q.2[c]).abs());
                dw = dw.max((p.3[c] - q.3[c]).abs());
                vmax = vmax.max(p.2[c].abs());
                wmax = wmax.max(p.3[c].abs());
            }
        }
        assert!(dx < 1e-14, "position {dx:e} m");
        assert!(dv < 1e-10 * vmax, "velocity {dv:e} of {vmax:e}");
        assert!(dw < 1e-10 * wmax, "spin {dw:e} of {wmax:e}");
    }
}
