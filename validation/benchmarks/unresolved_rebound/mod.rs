//! `unresolved-rebound` (seed section 4.2.1, Tables 4.1-4.2): a 0.5 mm particle of
//! density 2600, 5200 or 7600 kg/m^3 released at rest 4.5 mm above a no-slip wall in an
//! 8 mm box (x_cfd = 3.33 d, Di Felice, Model A, interval 100), hitting a DEM plane with
//! e = 0.051 and E = 5e6 Pa. Reported: the pre-impact collision Stokes number (eq 4.2)
//! and the restitution coefficient from the peak rebound height (eq 4.1).
//!
//! Set-up, references, bars and cost: `validation/benchmarks/unresolved_rebound/README.md`.

use crate::setups::unresolved_scene as scene;
use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::Result;

/// The benchmark's scene (the quick tier's first case), read as `proppant run` reads it.
pub const SCENE: &str = include_str!("scene.toml");
/// Its path from the repository root (named in errors, and what `proppant check` accepts).
pub const SCENE_FILE: &str = "validation/benchmarks/unresolved_rebound/scene.toml";

/// Release gap between the particle and the wall [m] (h_starting of eq 4.1; the scene's).
pub const RELEASE_GAP: f64 = 4.5e-3;
/// Seed Table 4.2: (density, pre-impact Stokes number, restitution).
pub const SEED_TABLE_4_2: [(f64, f64, f64); 3] = [
    (2600.0, 2.2, 0.006),
    (5200.0, 8.7, 0.012),
    (7600.0, 17.2, 0.018),
];
/// Bar: St_p within 10 % of the seed's.
const STOKES_TOLERANCE_PCT: f64 = 10.0;
/// Bar: e within 10 % of the seed's Table 4.2 value (the tolerance of its St_p column).
const RESTITUTION_TOLERANCE_PCT: f64 = 10.0;
/// Bar: e below 2 %.
const RESTITUTION_BAR: f64 = 0.02;

/// What one drop produced.
#[derive(Debug, Clone)]
pub struct Drop {
    /// Normal speed just before the first contact [m/s].
    pub impact_speed: f64,
    /// Collision Stokes number, eq 4.2 with m* = m, r* = r (particle-wall).
    pub stokes_number: f64,
    /// Peak gap after the first contact ended [m] (0 if the particle never separated).
    pub rebound_height: f64,
    /// sqrt(rebound_height / RELEASE_GAP), eq 4.1.
    pub restitution: f64,
    /// (time, gap) samples, one per CFD step.
    pub trajectory: Vec<(f64, f64)>,
}

/// The benchmark's scene with particle `density`, DEM step `dem_dt` and `interval` DEM steps
/// per CFD step.
pub fn drop_scene(density: f64, dem_dt: f64, interval: usize) -> Result<proppant::scene::Scene> {
    let mut s = scene::parse(SCENE, SCENE_FILE)?;
    scene::set_particle_density(&mut s, density)?;
    scene::set_time_steps(&mut s, dem_dt, interval)?;
    Ok(s)
}

/// Drop the particle of `drop_scene` (built through `proppant::scene::build`, stepped as
/// `proppant run` steps it) and measure its impact and rebound.
pub fn drop(s: &proppant::scene::Scene, progress: &dyn Progress, case: &str) -> Result<Drop> {
    let mut sim = scene::build(s, SCENE_FILE)?;
    let sphere = scene::settling_sphere(s)?;
    let r = 0.5 * sphere.particle_diameter;
    let mass = scene::dem(&sim)?.particles().mass[0];
    let end_time = s.time.end;
    let mut trajectory = Vec::new();
    let mut impact_speed = None;
    let mut separated_at = None;
    let mut peak: f64 = 0.0;
    'outer: while scene::running(&sim) {
        // DEM sub-steps are taken inside the coupled step; watch them at CFD-step resolution
        // by stepping the coupling once and sampling the state it leaves.
        let before = {
            let p = scene::dem(&sim)?.particles();
            (p.position[0][2] - r, p.velocity[0][2])
        };
        sim.step()?;
        let p = scene::dem(&sim)?.particles();
        let gap = p.position[0][2] - r;
        let vz = p.velocity[0][2];
        trajectory.push((sim.time(), gap));
        if impact_speed.is_none() && gap <= 0.0 {
            // speed at the last sample before contact
            impact_speed = Some(-before.1);
        }
        if impact_speed.is_some() {
            if separated_at.is_none() && gap > 0.0 && vz > 0.0 {
                separated_at = Some(sim.time());
            }
            if separated_at.is_some() {
                peak = peak.max(gap);
                if gap <= 0.0 || vz < 0.0 && gap < 0.5 * peak {
                    break 'outer;
                }
            }
            let t_impact = trajectory.iter().find(|(_, g)| *g <= 0.0).map(|(t, _)| *t);
            if let Some(t0) = t_impact {
                if sim.time() > t0 + 0.02 {
                    break 'outer; // settled without separating (or finished the rebound)
                }
            }
        }
        progress.update(case, sim.time() / end_time);
    }
    let impact_speed = impact_speed.ok_or_else(|| proppant::Error::Numerical {
        context: "unresolved-rebound".into(),
        detail: format!("the particle did not reach the wall within {end_time} s"),
    })?;
    let stokes_number = proppant::correlations::collision_stokes_number(
        mass,
        impact_speed,
        sphere.fluid_viscosity,
        r,
    )?;
    Ok(Drop {
        impact_speed,
        stokes_number,
        rebound_height: peak,
        restitution: (peak / RELEASE_GAP).sqrt(),
        trajectory,
    })
}

/// `unresolved-rebound`.
pub struct UnresolvedRebound;

impl Benchmark for UnresolvedRebound {
    fn name(&self) -> &'static str {
        "unresolved-rebound"
    }
    fn seed_section(&self) -> &'static str {
        "4.2.1, Tables 4.1-4.2"
    }
    fn description(&self) -> &'static str {
        "Elasto-hydrodynamic rebound under the unresolved coupling: a 0.5 mm sphere of \
         density 2600, 5200 or 7600 kg/m^3 falls from rest 4.5 mm onto a no-slip floor \
         (DEM plane, Hertz-Mindlin, e = 0.051, E = 5e6 Pa) in the ~8 mm box at x_cfd = 3.33 d \
         with Di Felice drag, Model A and the divided void fraction. The collision Stokes \
         number of eq 4.2 (m* = m, r* = r, u = the speed just before contact) is compared \
         with Table 4.2 within 10 %; the restitution coefficient of eq 4.1 from the peak \
         rebound height must stay below 2 % (Table 4.2: 0.6-1.8 %)."
    }
    fn references(&self) -> Vec<Reference> {
        vec![Reference::new(
            "Yamashiro (2021) Table 4.2 (CFDEM@coupling runs)",
            "seed dissertation, section 4.2.1 Table 4.2 (printed)",
        )]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        // the seed's single set-up at three DEM steps (the contact is what is resolved)
        let steps: &[(&str, f64)] = match tier {
            Tier::Quick => &[("dt=2e-6", 2e-6), ("dt=1e-6", 1e-6), ("dt=5e-7", 5e-7)],
            Tier::Full => &[("dt=8e-7", 8e-7), ("dt=4e-7", 4e-7), ("dt=2e-7", 2e-7)],
        };
        steps
            .iter()
            .map(|(l, dt)| Resolution::new(*l, *dt))
            .collect()
    }
    fn run(
        &self,
        _tier: Tier,
        resolution: &Resolution,
        progress: &dyn Progress,
    ) -> Result<RunOutput> {
        let dem_dt = resolution.size;
        // the seed's CFD step, 100 x 2e-7 s = 2e-5 s, at every DEM step
        let interval = ((2e-5 / dem_dt).round() as usize).max(1);
        let mut out = RunOutput::default();
        let mut fig = Figure::new(
            &format!("gap-{}", resolution.label.replace('=', "-")),
            &format!("Gap to the wall during the drop, {}", resolution.label),
            "time [s]",
            "gap [m]",
        );
        for (density, seed_st, seed_e) in SEED_TABLE_4_2 {
            let case = format!("rho={density}");
            let started = std::time::Instant::now();
            let drop = drop(&drop_scene(density, dem_dt, interval)?, progress, &case)?;
            let wall = started.elapsed().as_secs_f64();
            out.measurements.push(
                Measurement::relative(
                    &case,
                    "stokes-number",
                    drop.stokes_number,
                    seed_st,
                    STOKES_TOLERANCE_PCT,
                )
                .with_wall_s(wall),
            );
            out.measurements.push(
                Measurement::relative(
                    &case,
                    "restitution",
                    drop.restitution,
                    seed_e,
                    RESTITUTION_TOLERANCE_PCT,
                )
                .with_wall_s(wall),
            );
            // the bar itself: e below 2 % (absolute, against zero rebound)
            out.measurements.push(
                Measurement::absolute(
                    &case,
                    "restitution-abs",
                    drop.restitution,
                    0.0,
                    RESTITUTION_BAR,
                )
                .with_wall_s(wall),
            );
            let stride = (drop.trajectory.len() / 300).max(1);
            fig = fig.with_series(Series::new(
                case.clone(),
                drop.trajectory.iter().step_by(stride).copied().collect(),
                SeriesStyle::Line,
            ));
            out.notes.push(format!(
                "{case}, {}: impact speed {:.4} m/s, St_p {:.2} (seed {seed_st}), peak rebound \
                 {:.3e} m, e {:.4} (seed {seed_e})",
                resolution.label,
                drop.impact_speed,
                drop.stokes_number,
                drop.rebound_height,
                drop.restitution
            ));
        }
        out.figures.push(fig);
        Ok(out)
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "restitution-vs-stokes",
            "Restitution against pre-impact Stokes number (cf. seed Table 4.2)",
            "St_p",
            "e",
        );
        let seed: Vec<(f64, f64)> = SEED_TABLE_4_2.iter().map(|(_, st, e)| (*st, *e)).collect();
        fig = fig.with_series(Series::new("seed Table 4.2", seed, SeriesStyle::Markers));
        let mut labels: Vec<&str> = rows.iter().map(|r| r.resolution.as_str()).collect();
        labels.dedup();
        for res in labels {
            let mut pts = Vec::new();
            for (density, _, _) in SEED_TABLE_4_2 {
                let case = format!("rho={density}");
                let st = rows
                    .iter()
                    .find(|r| r.resolution == res && r.case == case && r.metric == "stokes-number");
                let e = rows
                    .iter()
                    .find(|r| r.resolution == res && r.case == case && r.metric == "restitution");
                if let (Some(st), Some(e)) = (st, e) {
                    pts.push((st.value, e.value));
                }
            }
            fig = fig.with_series(Series::new(
                format!("proppant {res}"),
                pts,
                SeriesStyle::LineMarkers,
            ));
        }
        fig = fig.with_series(Series::new(
            "bar e = 2 %",
            vec![(0.0, RESTITUTION_BAR), (20.0, RESTITUTION_BAR)],
            SeriesStyle::Dashed,
        ));
        vec![fig]
    }
}
