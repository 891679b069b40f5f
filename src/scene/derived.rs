//! Quantities derived from a scene before anything is built: the aperture, the fluid's
//! characteristic speed, the terminal settling of a grain and the characteristic impact
//! speed the DEM time-step guard starts from. `build` and `check` both use them.

use super::schema::{FluidBoundary, Scene, Wall};
use crate::correlations::{self, SettlingSphere, SingleSphereDrag};

/// The mechanical aperture a scene implies: a rough fracture's aperture, or the gap
/// between two parallel plane walls facing each other.
pub fn aperture(scene: &Scene) -> Option<f64> {
    for w in &scene.walls {
        if let Wall::RoughFracture { aperture, .. } = w {
            return Some(*aperture);
        }
    }
    let planes: Vec<([f64; 3], [f64; 3])> = scene
        .walls
        .iter()
        .filter_map(|w| match w {
            Wall::Plane { point, normal, .. } => {
                let n = (normal[0].powi(2) + normal[1].powi(2) + normal[2].powi(2)).sqrt();
                Some((*point, normal.map(|c| c / n)))
            }
            _ => None,
        })
        .collect();
    let mut gap: Option<f64> = None;
    for (i, (p, n)) in planes.iter().enumerate() {
        for (q, m) in &planes[i + 1..] {
            let dot = n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
            if dot < -1.0 + 1e-9 {
                let d = ((q[0] - p[0]) * n[0] + (q[1] - p[1]) * n[1] + (q[2] - p[2]) * n[2]).abs();
                if d > 0.0 {
                    gap = Some(gap.map_or(d, |g: f64| g.min(d)));
                }
            }
        }
    }
    gap
}

/// The fluid's characteristic speed: the forced mean velocity or the largest inlet speed.
pub fn fluid_speed(scene: &Scene) -> f64 {
    let Some(fl) = &scene.fluid else { return 0.0 };
    let mut u: f64 = fl
        .mean_velocity
        .map_or(0.0, |v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
    let b = &fl.boundary;
    for bc in [&b.x_min, &b.x_max, &b.y_min, &b.y_max, &b.z_min, &b.z_max] {
        if let FluidBoundary::Inlet { mean_velocity, .. } = bc {
            // a parabolic profile peaks at 1.5 x its mean between plates
            u = u.max(1.5 * mean_velocity.abs());
        }
    }
    u
}

/// Terminal settling (Dalla Valle drag, seed eqs 1.1-1.3), or why there is none.
pub fn terminal(
    sphere: &SettlingSphere,
) -> std::result::Result<correlations::TerminalSettling, String> {
    if sphere.gravity <= 0.0 {
        return Err("no gravity, no settling".into());
    }
    if sphere.particle_density <= sphere.fluid_density {
        return Err("particles not denser than the fluid".into());
    }
    correlations::terminal_settling(sphere, SingleSphereDrag::DallaValle)
        .map_err(|e| format!("no terminal settling: {e}"))
}

/// A characteristic impact speed for the Hertz time-step limit before anything
/// moves: the largest of the initial particle speeds, the wall speeds, the fluid's
/// speed and a settling speed — the terminal settling velocity of the largest
/// particle or 1.5 x the fluid's mean speed, doubled as the DEM guard's 2 max |v|,
/// with a fluid (drag caps the speed); the free-fall speed sqrt(2 |g| H) over the
/// domain extent H along gravity without one. The DEM guard raises it to 2 max |v|
/// as particles speed up.
pub fn characteristic_impact_speed(scene: &Scene) -> f64 {
    let g = scene.gravity;
    let g_norm = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    let height = if g_norm > 0.0 {
        (0..3)
            .map(|a| (g[a] / g_norm).abs() * scene.domain.size[a])
            .sum::<f64>()
    } else {
        0.0
    };
    let free_fall = (2.0 * g_norm * height).sqrt();
    let mut speed = match &scene.fluid {
        None => free_fall,
        Some(fl) => {
            let mut v: f64 = 0.0;
            for p in &scene.particles {
                let d = p.diameter.or(p.diameter_range.map(|r| r[1])).unwrap_or(0.0);
                let rho = scene
                    .materials
                    .iter()
                    .find(|m| m.name == p.material)
                    .map_or(0.0, |m| m.density);
                let sphere = SettlingSphere {
                    particle_diameter: d,
                    particle_density: rho,
                    fluid_density: fl.density,
                    fluid_viscosity: fl.viscosity,
                    gravity: g_norm,
                };
                if let Ok(t) = terminal(&sphere) {
                    v = v.max(t.velocity);
                }
            }
            // the DEM guard uses 2 max |v|: particles reach up to v_t, or 1.5 x the
            // fluid's mean speed (the centreline of a plane Poiseuille flow)
            2.0 * v.min(free_fall).max(1.5 * fluid_speed(scene))
        }
    };
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    for p in &scene.particles {
        speed = speed.max(norm(p.velocity));
    }
    for w in &scene.walls {
        if let Wall::Plane { velocity, .. } | Wall::Stl { velocity, .. } = w {
            speed = speed.max(norm(*velocity));
        }
    }
    speed
}
