//! Initial particle positions of a `[[particles]]` group: explicit centres, a
//! face-centred cubic lattice, random sequential addition without overlap, or a random
//! dense packing (`packing.rs`). Centres stay at least one radius inside the region, so
//! no sphere crosses it, except along a periodic axis the dense packing spans.

use super::packing;
use super::schema::{Domain, ParticleBoundary, ParticleGroup, Placement};
use crate::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::f64::consts::PI;

/// Random placement tries this many positions for one sphere before giving up.
const RANDOM_ATTEMPTS: usize = 2000;

/// Densest FCC spacing is sqrt(2) d (spheres touching); keep a 0.1 % gap.
const FCC_MIN_SPACING_FACTOR: f64 = std::f64::consts::SQRT_2 * 1.001;

/// One sphere to insert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    pub position: [f64; 3],
    pub radius: f64,
}

/// Positions and radii of group `k`; `existing` are spheres placed by earlier
/// groups (random placement avoids them). `file` names the scene in errors.
pub fn place_group(
    group: &ParticleGroup,
    k: usize,
    domain: &Domain,
    existing: &[Placed],
    file: &str,
) -> Result<Vec<Placed>> {
    let field = |s: &str| format!("{file}: particles[{k}].{s}");
    // the group index is mixed in, so two groups with the same (default) seed differ
    let mut rng =
        ChaCha8Rng::seed_from_u64(group.seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let (d_min, d_max) = match (group.diameter, group.diameter_range) {
        (Some(d), _) => (d, d),
        (None, Some([a, b])) => (a, b),
        (None, None) => {
            return Err(Error::invalid(
                field("diameter"),
                "missing",
                "one of diameter, diameter_range",
            ))
        }
    };
    let draw_radius = move |rng: &mut ChaCha8Rng| {
        if d_max > d_min {
            0.5 * rng.gen_range(d_min..=d_max)
        } else {
            0.5 * d_min
        }
    };
    let (lo, hi) = match &group.region {
        Some(r) => (r.min, r.max),
        None => (
            domain.origin,
            [0, 1, 2].map(|a| domain.origin[a] + domain.size[a]),
        ),
    };
    // Explicit centres are validated inside the domain; the particles may be larger than
    // the domain is thick (e.g. a sphere on a symmetry plane of a half-gap mesh).
    if group.placement == Placement::Explicit {
        return Ok(group
            .positions
            .iter()
            .map(|&position| Placed {
                position,
                radius: draw_radius(&mut rng),
            })
            .collect());
    }
    let r_max = 0.5 * d_max;
    for a in 0..3 {
        if hi[a] - lo[a] < 2.0 * r_max {
            return Err(Error::invalid(
                field("region"),
                format!("{lo:?} .. {hi:?}"),
                format!("at least the largest diameter {d_max} m along every axis"),
            ));
        }
    }
    let region_volume: f64 = (0..3).map(|a| hi[a] - lo[a]).product();
    // mean sphere volume: pi/6 E[d^3], E[d^3] = (b^4 - a^4) / (4 (b - a)) for d uniform on [a, b]
    let mean_d3 = if d_max > d_min {
        (d_max.powi(4) - d_min.powi(4)) / (4.0 * (d_max - d_min))
    } else {
        d_min.powi(3)
    };
    let count = match (group.count, group.volume_fraction) {
        (Some(n), _) => n,
        (None, Some(phi)) => {
            let n = (phi * region_volume / (PI / 6.0 * mean_d3)).round() as usize;
            if n == 0 {
                return Err(Error::invalid(
                    field("volume_fraction"),
                    phi,
                    format!(
                        "a fraction that gives at least one particle in a region of {region_volume:e} m^3"
                    ),
                ));
            }
            n
        }
        (None, None) => {
            return Err(Error::invalid(
                field("count"),
                "missing",
                "one of count, volume_fraction",
            ))
        }
    };
    match group.placement {
        Placement::Lattice => {
            let centres = fcc_lattice(lo, hi, r_max, count).ok_or_else(|| {
                let most = fcc_points(lo, hi, r_max, FCC_MIN_SPACING_FACTOR * d_max).len();
                Error::invalid(
                    field(if group.count.is_some() {
                        "count"
                    } else {
                        "volume_fraction"
                    }),
                    format!("{count} particles"),
                    format!("at most {most} on the densest lattice that fits the region"),
                )
            })?;
            Ok(centres
                .into_iter()
                .map(|position| Placed {
                    position,
                    radius: draw_radius(&mut rng),
                })
                .collect())
        }
        Placement::Random => {
            let mut hash = SpatialHash::new(2.0 * r_max.max(max_radius(existing)));
            for (i, p) in existing.iter().enumerate() {
                hash.insert(p.position, i);
            }
            let mut all: Vec<Placed> = existing.to_vec();
            for placed in 0..count {
                let radius = draw_radius(&mut rng);
                let mut ok = false;
                for _ in 0..RANDOM_ATTEMPTS {
                    let x = [0, 1, 2].map(|a| rng.gen_range(lo[a] + radius..=hi[a] - radius));
                    if hash.is_free(x, radius, &all) {
                        hash.insert(x, all.len());
                        all.push(Placed {
                            position: x,
                            radius,
                        });
                        ok = true;
                        break;
                    }
                }
                if !ok {
                    let reached: f64 = all[existing.len()..]
                        .iter()
                        .map(|p| 4.0 / 3.0 * PI * p.radius.powi(3))
                        .sum::<f64>()
                        / region_volume
                        + 0.0;
                    return Err(Error::invalid(
                        field(if group.count.is_some() {
                            "count"
                        } else {
                            "volume_fraction"
                        }),
                        format!("{count} particles"),
                        format!(
                            "what random placement without overlap can reach: it placed {placed} (volume fraction {reached:.3}); use placement = \"lattice\" for denser packings"
                        ),
                    ));
                }
            }
            Ok(all.split_off(existing.len()))
        }
        Placement::RandomDense => {
            let count_field = field(if group.count.is_some() {
                "count"
            } else {
                "volume_fraction"
            });
            let radii: Vec<f64> = (0..count).map(|_| draw_radius(&mut rng)).collect();
            let solid: f64 = radii.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).sum();
            let fraction = solid / region_volume;
            if fraction > packing::MAX_VOLUME_FRACTION {
                return Err(Error::invalid(
                    count_field,
                    format!("{count} particles (volume fraction {fraction:.4})"),
                    format!(
                        "a solid fraction of the region in (0, {}] for placement = \"random-dense\"",
                        packing::MAX_VOLUME_FRACTION
                    ),
                ));
            }
            // periodic where the region spans a periodic axis of the domain
            let periodic = [0, 1, 2].map(|a| {
                let tol = 1e-9 * domain.size[a];
                domain.particle_boundary[a] == ParticleBoundary::Periodic
                    && (lo[a] - domain.origin[a]).abs() <= tol
                    && (hi[a] - domain.origin[a] - domain.size[a]).abs() <= tol
            });
            for a in 0..3 {
                let shortest = packing::min_periodic_length(d_max);
                if periodic[a] && hi[a] - lo[a] < shortest {
                    return Err(Error::invalid(
                        field("region"),
                        format!("{lo:?} .. {hi:?}"),
                        format!("at least {shortest} m (twice the largest diameter) along the periodic axis {a}"),
                    ));
                }
            }
            let obstacles: Vec<([f64; 3], f64)> =
                existing.iter().map(|p| (p.position, p.radius)).collect();
            let bx = packing::PackBox { lo, hi, periodic };
            match packing::pack(&radii, &bx, &obstacles, &mut rng) {
                Ok((centres, _sweeps)) => Ok(centres
                    .into_iter()
                    .zip(radii)
                    .map(|(position, radius)| Placed { position, radius })
                    .collect()),
                Err(left) => Err(Error::invalid(
                    count_field,
                    format!("{count} particles (volume fraction {fraction:.4})"),
                    format!(
                        "what random-dense packing reaches in this region: {} pairs still overlap (by up to {:.2e} of their contact distance) after {} sweeps; use a lower fraction or a larger region",
                        left.overlapping_pairs, left.worst_overlap, left.sweeps
                    ),
                )),
            }
        }
        Placement::Explicit => unreachable!("handled above"),
    }
}

fn max_radius(p: &[Placed]) -> f64 {
    p.iter().map(|p| p.radius).fold(0.0, f64::max)
}

/// FCC points (4 per cubic cell of edge `spacing`) with centres in [lo + r, hi - r],
/// ordered bottom-up (z, then y, then x).
fn fcc_points(lo: [f64; 3], hi: [f64; 3], r: f64, spacing: f64) -> Vec<[f64; 3]> {
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let n = [0, 1, 2].map(|a| ((hi[a] - lo[a] - 2.0 * r) / spacing).floor() as usize + 1);
    let mut pts = Vec::new();
    for k in 0..n[2] {
        for half_z in [0.0, 0.5] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    for b in basis.iter().filter(|b| b[2] == half_z) {
                        let x = [
                            lo[0] + r + (i as f64 + b[0]) * spacing,
                            lo[1] + r + (j as f64 + b[1]) * spacing,
                            lo[2] + r + (k as f64 + b[2]) * spacing,
                        ];
                        if (0..3).all(|a| x[a] <= hi[a] - r) {
                            pts.push(x);
                        }
                    }
                }
            }
        }
    }
    pts.sort_by(|a, b| a[2].total_cmp(&b[2]).then(a[1].total_cmp(&b[1])));
    pts
}

/// `count` FCC points: the loosest lattice (spacing shrunk in 2 % steps from the one
/// that would spread `count` points over the region) that holds them; the lowest
/// `count` points are used. None when even the densest lattice is too small.
fn fcc_lattice(lo: [f64; 3], hi: [f64; 3], r: f64, count: usize) -> Option<Vec<[f64; 3]>> {
    let volume: f64 = (0..3).map(|a| hi[a] - lo[a]).product();
    let densest = FCC_MIN_SPACING_FACTOR * 2.0 * r;
    let mut spacing = (4.0 * volume / count as f64).cbrt().max(densest);
    loop {
        let mut pts = fcc_points(lo, hi, r, spacing);
        if pts.len() >= count {
            pts.truncate(count);
            return Some(pts);
        }
        if spacing <= densest {
            return None;
        }
        spacing = (spacing * 0.98).max(densest);
    }
}

/// Uniform hash grid of cell edge >= the largest diameter, for overlap tests.
struct SpatialHash {
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl SpatialHash {
    fn new(cell: f64) -> Self {
        Self {
            cell: cell.max(f64::MIN_POSITIVE),
            cells: HashMap::new(),
        }
    }
    fn key(&self, x: [f64; 3]) -> [i64; 3] {
        x.map(|v| (v / self.cell).floor() as i64)
    }
    fn insert(&mut self, x: [f64; 3], i: usize) {
        let k = self.key(x);
        self.cells.entry(k).or_default().push(i);
    }
    fn is_free(&self, x: [f64; 3], radius: f64, all: &[Placed]) -> bool {
        let k = self.key(x);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = self.cells.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else {
                        continue;
                    };
                    for &j in list {
                        let p = &all[j];
                        let d2: f64 = (0..3).map(|a| (x[a] - p.position[a]).powi(2)).sum();
                        let reach = radius + p.radius;
                        if d2 < reach * reach {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::schema::{ParticleBoundary, Region};

    fn group(placement: Placement, count: Option<usize>, phi: Option<f64>) -> ParticleGroup {
        ParticleGroup {
            material: "sand".into(),
            diameter: Some(1e-3),
            diameter_range: None,
            placement,
            region: Some(Region {
                min: [0.0; 3],
                max: [1e-2; 3],
            }),
            count,
            volume_fraction: phi,
            positions: vec![],
            velocity: [0.0; 3],
            seed: 1,
            fixed: false,
        }
    }

    fn domain() -> Domain {
        Domain {
            size: [1e-2; 3],
            origin: [0.0; 3],
            particle_boundary: [ParticleBoundary::Reflect; 3],
        }
    }

    fn min_gap(p: &[Placed]) -> f64 {
        let mut gap = f64::INFINITY;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d: f64 = (0..3)
                    .map(|a| (p[i].position[a] - p[j].position[a]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                gap = gap.min(d - p[i].radius - p[j].radius);
            }
        }
        gap
    }

    #[test]
    fn lattice_reaches_dense_fractions_without_overlap() {
        let g = group(Placement::Lattice, None, Some(0.55));
        let p = place_group(&g, 0, &domain(), &[], "s.toml").unwrap();
        let expected = (0.55 * 1e-6 / (PI / 6.0 * 1e-9)).round() as usize;
        assert_eq!(p.len(), expected);
        assert!(min_gap(&p) >= 0.0, "{}", min_gap(&p));
        assert!(p
            .iter()
            .all(|q| (0..3).all(|a| q.position[a] >= 5e-4 && q.position[a] <= 1e-2 - 5e-4)));
    }

    #[test]
    fn lattice_refuses_more_than_fits() {
        let g = group(Placement::Lattice, Some(100_000), None);
        let e = place_group(&g, 2, &domain(), &[], "s.toml").unwrap_err();
        assert!(
            e.to_string().contains("particles[2].count") && e.to_string().contains("at most"),
            "{e}"
        );
    }

    #[test]
    fn random_is_reproducible_and_free_of_overlap() {
        let g = group(Placement::Random, None, Some(0.1));
        let a = place_group(&g, 0, &domain(), &[], "s.toml").unwrap();
        let b = place_group(&g, 0, &domain(), &[], "s.toml").unwrap();
        assert_eq!(a, b);
        assert!(min_gap(&a) >= 0.0);
        // a second group avoids the first
        let c = place_group(&g, 1, &domain(), &a, "s.toml").unwrap();
        let mut all = a.clone();
        all.extend(c);
        assert!(min_gap(&all) >= 0.0);
    }

    #[test]
    fn random_refuses_jammed_fractions_by_name() {
        let g = group(Placement::Random, None, Some(0.6));
        let e = place_group(&g, 0, &domain(), &[], "s.toml").unwrap_err();
        assert!(
            e.to_string().contains("volume_fraction") && e.to_string().contains("lattice"),
            "{e}"
        );
    }

    #[test]
    fn random_dense_reaches_055_reproducibly_and_avoids_earlier_groups() {
        let mut g = group(Placement::RandomDense, None, Some(0.55));
        g.diameter = None;
        g.diameter_range = Some([4e-4, 6e-4]);
        let a = place_group(&g, 0, &domain(), &[], "s.toml").unwrap();
        let b = place_group(&g, 0, &domain(), &[], "s.toml").unwrap();
        assert_eq!(a, b);
        let reached: f64 = a
            .iter()
            .map(|p| 4.0 / 3.0 * PI * p.radius.powi(3))
            .sum::<f64>()
            / 1e-6;
        assert!((reached - 0.55).abs() < 0.01, "{reached}");
        assert!(min_gap(&a) >= 0.0, "{}", min_gap(&a));
        g.seed = 2;
        assert_ne!(place_group(&g, 0, &domain(), &[], "s.toml").unwrap(), a);
        // layers: a bed at 0.55 in the lower half, then a second group at 0.55 in a region
        // that overlaps the bed's top by a diameter; the bed does not move
        let mut lower = g.clone();
        lower.region = Some(Region {
            min: [0.0; 3],
            max: [1e-2, 1e-2, 5e-3],
        });
        let first = place_group(&lower, 0, &domain(), &[], "s.toml").unwrap();
        let mut upper = g.clone();
        upper.region = Some(Region {
            min: [0.0, 0.0, 4.5e-3],
            max: [1e-2; 3],
        });
        let c = place_group(&upper, 1, &domain(), &first, "s.toml").unwrap();
        assert!(c
            .iter()
            .all(|p| p.position[2] >= 4.5e-3 + p.radius && p.position[2] <= 1e-2 - p.radius));
        let mut all = first;
        all.extend(c);
        assert!(min_gap(&all) >= 0.0, "{}", min_gap(&all));
    }

    #[test]
    fn random_dense_is_periodic_across_a_periodic_domain() {
        let mut d = domain();
        d.particle_boundary[0] = ParticleBoundary::Periodic;
        let mut g = group(Placement::RandomDense, None, Some(0.4));
        g.region = None;
        let p = place_group(&g, 0, &d, &[], "s.toml").unwrap();
        // centres cross the seam on x, and no pair overlaps through it (nearest image)
        assert!(p.iter().any(|q| q.position[0] < q.radius));
        assert!(p
            .iter()
            .all(|q| q.position[0] >= 0.0 && q.position[0] < 1e-2));
        let mut gap = f64::INFINITY;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let mut dx = p[i].position[0] - p[j].position[0];
                dx -= 1e-2 * (dx / 1e-2).round();
                let d2 = dx * dx
                    + (1..3)
                        .map(|a| (p[i].position[a] - p[j].position[a]).powi(2))
                        .sum::<f64>();
                gap = gap.min(d2.sqrt() - p[i].radius - p[j].radius);
            }
        }
        assert!(gap >= 0.0, "{gap}");
    }

    #[test]
    fn random_dense_refuses_what_it_cannot_reach_by_name() {
        // more than the limit, by count (the fraction of the drawn sizes)
        let g = group(Placement::RandomDense, Some(1200), None);
        let e = place_group(&g, 3, &domain(), &[], "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("particles[3].count") && e.contains("0.58") && e.contains("random-dense"),
            "{e}"
        );
        // below the limit, but 6 centres in a cube of 0.9 diameters cannot all be a
        // diameter apart (the best known spread of 6 points in a unit cube is
        // 3 sqrt(2) / 4 = 1.06 < 1 / 0.9)
        let mut g = group(Placement::RandomDense, None, Some(0.45));
        g.region = Some(Region {
            min: [0.0; 3],
            max: [1.9e-3; 3],
        });
        let e = place_group(&g, 0, &domain(), &[], "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("particles[0].volume_fraction") && e.contains("still overlap"),
            "{e}"
        );
    }
}
