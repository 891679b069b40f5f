//! `dem-contact`: single normal and oblique impacts of the DEM contact law against the
//! requested restitution coefficient, the analytic Hertz contact time (seed eq 3.5) and
//! LIGGGHTS 3.8 runs of the same impacts (reference-data/dem_single_impact_liggghts.csv; for
//! the half-step option, reference-data/dem_contact_liggghts_half_step_restitution_computed.csv).
//!
//! Set-up, references, bars and cost: `validation/benchmarks/dem_contact/README.md`.

use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::dem::{ContactModel, DampingVelocity};
use proppant::scene::schema::{
    ContactModelName, DampingVelocityName, Dem, TimeStep as SceneTimeStep,
};
use proppant::scene::{Scene, Simulation};
use proppant::Result;

/// Sphere of the issue: d = 0.5 mm, rho = 2600 kg/m^3, E = 5e6 Pa, nu = 0.3.
pub const RADIUS: f64 = 2.5e-4;
pub const DENSITY: f64 = 2600.0;
pub const YOUNGS_MODULUS: f64 = 5e6;
pub const POISSON_RATIO: f64 = 0.3;

/// Contact partner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Partner {
    /// A plane of the same material (LIGGGHTS wall/gran: R* = r, m* = m).
    Wall,
    /// An identical free sphere.
    Particle,
}

/// What one impact produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactResult {
    /// Rebound normal relative speed / impact normal relative speed.
    pub restitution: f64,
    /// Contact duration from the interpolated start and end of overlap [s].
    pub duration: f64,
    /// Rebound velocity of the (first) sphere: normal (along +n) and tangential [m/s].
    pub rebound_normal_velocity: f64,
    pub rebound_tangential_velocity: f64,
    /// Rebound spin about the axis n x t [rad/s].
    pub rebound_spin: f64,
}

/// Mass of the sphere [kg].
pub fn sphere_mass() -> f64 {
    DENSITY * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3)
}

/// Analytic Hertz contact time of seed eq 3.5 for the sphere.
pub fn analytic_hertz_duration(partner: Partner, impact_speed: f64) -> f64 {
    let m = sphere_mass();
    let y = YOUNGS_MODULUS / (2.0 * (1.0 - POISSON_RATIO * POISSON_RATIO));
    let (m_eff, r_eff) = match partner {
        Partner::Wall => (m, RADIUS),
        Partner::Particle => (m / 2.0, RADIUS / 2.0),
    };
    proppant::dem::hertz_time(m_eff, r_eff, y, impact_speed)
}

/// The base scene of a wall impact (a sphere and a plane), `wall.toml` beside this file.
pub const WALL_SCENE: &str = include_str!("wall.toml");
/// The base scene of a particle-particle impact (two spheres), `pair.toml` beside this file.
pub const PAIR_SCENE: &str = include_str!("pair.toml");

/// The path a scene of this benchmark is named by in errors.
fn scene_path(partner: Partner) -> std::path::PathBuf {
    crate::repository_root()
        .join("validation/benchmarks/dem_contact")
        .join(match partner {
            Partner::Wall => "wall.toml",
            Partner::Particle => "pair.toml",
        })
}

/// The scene of one impact: the base scene of `partner` with restitution `e`, friction `mu`,
/// the sphere(s) `gap` apart moving at relative normal speed `normal_speed` and tangential
/// speed `tangential_speed`, the contact law `model`, the damping scheme `damping` and
/// the time step `dt` (None = the automatic step; Some = fixed, with the guard's fractions
/// at 1: the dt study goes beyond the guard on purpose). Validated again after the changes.
#[allow(clippy::too_many_arguments)]
pub fn impact_scene(
    partner: Partner,
    e: f64,
    mu: f64,
    normal_speed: f64,
    tangential_speed: f64,
    gap: f64,
    dt: Option<f64>,
    model: ContactModel,
    damping: DampingVelocity,
) -> Result<Scene> {
    let path = scene_path(partner);
    let file = path.display().to_string();
    let mut scene = Scene::from_toml_str(
        match partner {
            Partner::Wall => WALL_SCENE,
            Partner::Particle => PAIR_SCENE,
        },
        &file,
    )?;
    scene.materials[0].restitution = e;
    scene.materials[0].friction = mu;
    match partner {
        Partner::Wall => {
            scene.particles[0].positions = vec![[0.0, 0.0, RADIUS + gap]];
            scene.particles[0].velocity = [tangential_speed, 0.0, -normal_speed];
        }
        Partner::Particle => {
            let z = RADIUS + 0.5 * gap;
            scene.particles[0].positions = vec![[0.0, 0.0, z]];
            scene.particles[0].velocity = [0.5 * tangential_speed, 0.0, -0.5 * normal_speed];
            scene.particles[1].positions = vec![[0.0, 0.0, -z]];
            scene.particles[1].velocity = [-0.5 * tangential_speed, 0.0, 0.5 * normal_speed];
        }
    }
    let (contact_model, normal_stiffness, tangential_stiffness) = match model {
        ContactModel::HertzMindlin => (ContactModelName::HertzMindlin, None, None),
        ContactModel::LinearSpringDashpot {
            normal_stiffness,
            tangential_stiffness,
        } => (
            ContactModelName::LinearSpringDashpot,
            Some(normal_stiffness),
            Some(tangential_stiffness),
        ),
    };
    scene.dem = Some(Dem {
        contact_model,
        normal_stiffness,
        tangential_stiffness,
        damping_velocity: match damping {
            DampingVelocity::Predicted => DampingVelocityName::Predicted,
            DampingVelocity::HalfStep => DampingVelocityName::HalfStep,
        },
    });
    if let Some(dt) = dt {
        scene.time.dem_dt = SceneTimeStep::Fixed(dt);
        scene.time.rayleigh_fraction = 1.0;
        scene.time.hertz_fraction = 1.0;
    }
    proppant::scene::validate::validate(&scene, &file)?;
    Ok(scene)
}

/// One impact: normal speed `normal_speed` (relative), tangential speed `tangential_speed`
/// (of the sphere, wall case), restitution `e`, friction `mu`, at time step `dt`
/// (None = the automatic step of the scene's guard), run through `scene::build` and the
/// `Simulation` driver as `proppant run` does.
#[allow(clippy::too_many_arguments)]
pub fn single_impact(
    partner: Partner,
    e: f64,
    mu: f64,
    normal_speed: f64,
    tangential_speed: f64,
    dt: Option<f64>,
    model: ContactModel,
    damping: DampingVelocity,
) -> Result<(ImpactResult, f64)> {
    let estimate = analytic_hertz_duration(partner, normal_speed.max(1e-6));
    // start with a gap crossed in ~0.1 contact durations; that is (k/10) steps at
    // dt = T_contact/k (and 5 for pp at the automatic step, T/50), so there the contact starts
    // on a step boundary in exact arithmetic and round-off picks the step (README, conditioning)
    let gap = 0.1 * estimate * normal_speed;
    let scene = impact_scene(
        partner,
        e,
        mu,
        normal_speed,
        tangential_speed,
        gap,
        dt,
        model,
        damping,
    )?;
    let mut sim = proppant::scene::build(&scene, &scene_path(partner))?;
    let gap_of = |sim: &Simulation| -> Result<f64> {
        let p = dem_of(sim)?.particles();
        Ok(match partner {
            Partner::Wall => p.position[0][2] - RADIUS,
            Partner::Particle => p.position[0][2] - p.position[1][2] - 2.0 * RADIUS,
        })
    };
    let mut previous_gap = gap_of(&sim)?;
    let mut start = None;
    let mut end = None;
    let limit_time = 0.2 * estimate + 5.0 * estimate / e.max(0.05);
    while end.is_none() {
        sim.step()?;
        let g = gap_of(&sim)?;
        let t = sim.time();
        let dt_now = sim.dt();
        if start.is_none() && g < 0.0 && previous_gap >= 0.0 {
            start = Some(t - dt_now + dt_now * previous_gap / (previous_gap - g));
        } else if start.is_some() && g >= 0.0 && previous_gap < 0.0 {
            end = Some(t - dt_now + dt_now * previous_gap / (previous_gap - g));
        }
        previous_gap = g;
        if sim.time() > limit_time {
            return Err(proppant::Error::Numerical {
                context: "single_impact".into(),
                detail: format!("no separation within {limit_time:e} s"),
            });
        }
    }
    // one more step so that no contact force acts on the recorded velocities
    sim.step()?;
    let p = dem_of(&sim)?.particles();
    let (vn, vt, spin) = match partner {
        Partner::Wall => (p.velocity[0][2], p.velocity[0][0], p.angular_velocity[0][1]),
        Partner::Particle => (
            p.velocity[0][2] - p.velocity[1][2],
            p.velocity[0][0],
            p.angular_velocity[0][1],
        ),
    };
    let duration = match (start, end) {
        (Some(s), Some(e)) => e - s,
        _ => f64::NAN,
    };
    Ok((
        ImpactResult {
            restitution: vn / normal_speed,
            duration,
            rebound_normal_velocity: vn,
            rebound_tangential_velocity: vt,
            rebound_spin: spin,
        },
        sim.dt(),
    ))
}

/// The DEM system of a built impact scene.
fn dem_of(sim: &Simulation) -> Result<&proppant::dem::DemSystem> {
    sim.dem()
        .ok_or_else(|| proppant::Error::Fault("a dem-contact scene has particles".into()))
}

/// The automatic time step the scene's guard picks for an impact (2 max|v| as impact
/// speed), before the first step.
pub fn auto_time_step(partner: Partner, normal_speed: f64, tangential_speed: f64) -> Result<f64> {
    let scene = impact_scene(
        partner,
        0.5,
        0.0,
        normal_speed,
        tangential_speed,
        0.5 * RADIUS,
        None,
        ContactModel::HertzMindlin,
        DampingVelocity::Predicted,
    )?;
    let sim = proppant::scene::build(&scene, &scene_path(partner))?;
    Ok(dem_of(&sim)?.time_step_limits().max_dt)
}

/// One LIGGGHTS 3.8 single-impact row of reference-data/dem_single_impact_liggghts.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct LiggghtsImpact {
    pub case: String,
    pub restitution_requested: f64,
    pub friction: f64,
    pub normal_speed: f64,
    pub tangential_speed: f64,
    pub dt: f64,
    pub restitution: f64,
    pub duration: f64,
    pub rebound_normal_velocity: f64,
    pub rebound_tangential_velocity: f64,
    pub rebound_spin: f64,
}

/// The LIGGGHTS runs of benches/peers/liggghts_single_impact.sh (numbers as LIGGGHTS printed them).
pub fn liggghts_impacts() -> Result<Vec<LiggghtsImpact>> {
    let text = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../reference-data/dem_single_impact_liggghts.csv"
    ));
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |k: usize| -> Result<f64> {
            f.get(k)
                .and_then(|v| v.trim().parse::<f64>().ok())
                .ok_or_else(|| proppant::Error::Io {
                    path: "reference-data/dem_single_impact_liggghts.csv".into(),
                    detail: format!("bad field {k} in line {line}"),
                })
        };
        rows.push(LiggghtsImpact {
            case: f[0].to_string(),
            restitution_requested: num(1)?,
            friction: num(2)?,
            normal_speed: num(3)?,
            tangential_speed: num(4)?,
            dt: num(5)?,
            restitution: num(6)?,
            duration: num(7)?,
            rebound_normal_velocity: num(8)?,
            rebound_tangential_velocity: num(9)?,
            rebound_spin: num(10)?,
        });
    }
    Ok(rows)
}

/// One row of reference-data/dem_contact_liggghts_half_step_restitution_computed.csv: LIGGGHTS
/// 3.8's realised restitution for one normal impact at one time step.
#[derive(Debug, Clone, PartialEq)]
pub struct LiggghtsHalfStep {
    pub partner: Partner,
    pub restitution_requested: f64,
    pub impact_speed: f64,
    /// 0 = the automatic step of the library's guard; k = dt fixed at T_contact / k.
    pub divisor: f64,
    /// LIGGGHTS' first time step [s] (the automatic step changes as the guard re-evaluates it).
    pub dt_first: f64,
    pub restitution: f64,
}

/// The LIGGGHTS runs of validation/benchmarks/dem_contact/liggghts/half_step_restitution.py.
pub fn liggghts_half_step_restitutions() -> Result<Vec<LiggghtsHalfStep>> {
    const PATH: &str = "reference-data/dem_contact_liggghts_half_step_restitution_computed.csv";
    let text = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../reference-data/dem_contact_liggghts_half_step_restitution_computed.csv"
    ));
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let bad = |k: usize| proppant::Error::Io {
            path: PATH.into(),
            detail: format!("bad field {k} in line {line}"),
        };
        let num = |k: usize| -> Result<f64> {
            f.get(k)
                .and_then(|v| v.trim().parse::<f64>().ok())
                .ok_or_else(|| bad(k))
        };
        let partner = match f.first().map(|v| v.trim()) {
            Some("wall") => Partner::Wall,
            Some("pp") => Partner::Particle,
            _ => return Err(bad(0)),
        };
        rows.push(LiggghtsHalfStep {
            partner,
            restitution_requested: num(1)?,
            impact_speed: num(2)?,
            divisor: num(4)?,
            dt_first: num(5)?,
            restitution: num(9)?,
        });
    }
    Ok(rows)
}

/// Requested restitution coefficients of the issue (plus 0.5 for the LIGGGHTS durations and 1).
pub const RESTITUTIONS: [f64; 7] = [0.051, 0.3, 0.5, 0.6, 0.9, 0.95, 1.0];
/// Impact speeds [m/s].
pub const SPEEDS: [f64; 3] = [0.01, 0.1, 1.0];
/// Time steps of the error-against-dt study, as fractions of the contact time.
pub const DT_DIVISORS: [f64; 3] = [20.0, 200.0, 2000.0];

/// Bar on the realised restitution against the requested e, at every time step [%].
pub const RESTITUTION_BAR_PCT: f64 = 0.1;
/// Bar on the e = 1 contact duration against the Hertz time of eq 3.5, at every step [%].
pub const HERTZ_DURATION_BAR_PCT: f64 = 1.0;
/// Bar on the comparisons with the LIGGGHTS 3.8 runs (durations, oblique rebound) [%].
pub const LIGGGHTS_BAR_PCT: f64 = 0.5;
/// The rows of the half-step damping option (`damping_velocity = "half-step"`, LIGGGHTS' own
/// scheme, not the default): the realised e against LIGGGHTS 3.8's realised e for the same
/// impact at the same time step.
pub const HALF_STEP_METRIC: &str = "restitution-liggghts-half-step-vs-liggghts";
/// Bar on the half-step rows against LIGGGHTS [%]: both codes integrate the same scheme from
/// the same doubles, so only round-off separates them (measured at most 1.3e-15 relative,
/// README); 1e-6 % = 1e-8 relative, far below every real difference seen (one force
/// evaluated at v(n) instead of v(n-1/2) moves e by 4.0e-4 relative).
pub const HALF_STEP_BAR_PCT: f64 = 1e-6;

/// What one resolution of the benchmark runs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    partner: Partner,
    speed: f64,
    /// None = the automatic (default) time step; Some(k) = T_contact / k.
    divisor: Option<f64>,
    dt: f64,
}

fn plans(tier: Tier) -> Result<Vec<Plan>> {
    let mut out = Vec::new();
    let divisors: &[f64] = match tier {
        Tier::Quick => &DT_DIVISORS,
        Tier::Full => &[20.0, 50.0, 200.0, 500.0, 2000.0],
    };
    for partner in [Partner::Wall, Partner::Particle] {
        for &speed in &SPEEDS {
            out.push(Plan {
                partner,
                speed,
                divisor: None,
                dt: auto_time_step(partner, speed, 0.0)?,
            });
        }
    }
    // the oblique impact at its own default step
    out.push(Plan {
        partner: Partner::Wall,
        speed: -0.1,
        divisor: None,
        dt: auto_time_step(Partner::Wall, 0.1, 0.1)?,
    });
    for &k in divisors {
        for partner in [Partner::Wall, Partner::Particle] {
            for &speed in &SPEEDS {
                out.push(Plan {
                    partner,
                    speed,
                    divisor: Some(k),
                    dt: analytic_hertz_duration(partner, speed) / k,
                });
            }
        }
    }
    Ok(out)
}

fn label(dt: f64) -> String {
    format!("dt={dt:.4e}")
}

fn partner_name(p: Partner) -> &'static str {
    match p {
        Partner::Wall => "wall",
        Partner::Particle => "pp",
    }
}

/// The `dem-contact` benchmark.
pub struct DemContact;

impl Benchmark for DemContact {
    fn name(&self) -> &'static str {
        "dem-contact"
    }
    fn seed_section(&self) -> &'static str {
        "3.1.1, eqs 3.3-3.5"
    }
    fn description(&self) -> &'static str {
        "Single normal impacts of a 0.5 mm sphere (rho 2600, E 5e6 Pa, nu 0.3, no gravity) on a plane \
         of the same material and on an identical sphere, with the Hertz-Mindlin law of LIGGGHTS 3.8: \
         realised restitution against the requested e (0.051 to 0.95) at impact speeds 0.01, 0.1 and 1 m/s, \
         at the automatic (default) time step and at T_contact/20 to T_contact/2000; contact duration for \
         e = 1 against the analytic Hertz time (eq 3.5) and for e = 0.051, 0.5, 0.95 against LIGGGHTS 3.8; \
         an oblique frictional impact (e 0.5, mu 0.6, normal and tangential speed 0.1 m/s) against \
         LIGGGHTS 3.8. The half-step damping option (LIGGGHTS' own scheme) is run on every normal impact \
         and compared with LIGGGHTS 3.8 runs of the same impact at the same time step. Every row is gated at every time step."
    }
    fn references(&self) -> Vec<Reference> {
        vec![
            Reference::new(
                "requested restitution coefficient",
                "input of the LIGGGHTS 3.8 damping law (reference-data/hertz_mindlin_liggghts_example_computed.csv, formulas)",
            ),
            Reference::new(
                "Hertz contact time, seed eq 3.5",
                "T = 2.8683 (m*^2 / (r* u E*^2))^(1/5), computed",
            ),
            Reference::new(
                "LIGGGHTS 3.8 single impacts",
                "reference-data/dem_single_impact_liggghts.csv, MEASURED here with LIGGGHTS-PUBLIC 3.8.0 at dt = 1e-8 s by benches/peers/liggghts_single_impact.sh",
            ),
            Reference::new(
                "LIGGGHTS 3.8 half-step restitution at the benchmark's time steps",
                "reference-data/dem_contact_liggghts_half_step_restitution_computed.csv, COMPUTED with LIGGGHTS-PUBLIC 3.8.0 by validation/benchmarks/dem_contact/liggghts/half_step_restitution.py",
            ),
        ]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        plans(tier)
            .unwrap_or_default()
            .iter()
            .map(|p| Resolution::new(label(p.dt), p.dt))
            .collect()
    }
    fn run(
        &self,
        tier: Tier,
        resolution: &Resolution,
        progress: &dyn Progress,
    ) -> Result<RunOutput> {
        let all = plans(tier)?;
        let Some(plan) = all
            .iter()
            .find(|p| label(p.dt) == resolution.label)
            .copied()
        else {
            return Err(proppant::Error::invalid(
                "dem-contact resolution",
                &resolution.label,
                "one of the labels of resolutions()",
            ));
        };
        let mut out = RunOutput::default();
        let hertz = ContactModel::HertzMindlin;
        let liggghts = liggghts_impacts()?;
        let half_step_refs = liggghts_half_step_restitutions()?;
        let dt = if plan.divisor.is_some() {
            Some(plan.dt)
        } else {
            None
        };
        if plan.speed < 0.0 {
            // oblique impact against LIGGGHTS
            let Some(lig) = liggghts.iter().find(|r| r.case.contains("oblique")) else {
                return Err(proppant::Error::Io {
                    path: "reference-data/dem_single_impact_liggghts.csv".into(),
                    detail: "no oblique row".into(),
                });
            };
            let (r, _) = single_impact(
                Partner::Wall,
                lig.restitution_requested,
                lig.friction,
                lig.normal_speed,
                lig.tangential_speed,
                None,
                hertz,
                DampingVelocity::Predicted,
            )?;
            let case = format!(
                "wall e={} u={} mu={}",
                lig.restitution_requested, lig.normal_speed, lig.friction
            );
            for (metric, value, reference) in [
                (
                    "oblique-rebound-normal-velocity",
                    r.rebound_normal_velocity,
                    lig.rebound_normal_velocity,
                ),
                (
                    "oblique-rebound-tangential-velocity",
                    r.rebound_tangential_velocity,
                    lig.rebound_tangential_velocity,
                ),
                ("oblique-rebound-spin", r.rebound_spin, lig.rebound_spin),
            ] {
                out.measurements.push(Measurement::relative(
                    &case,
                    metric,
                    value,
                    reference,
                    LIGGGHTS_BAR_PCT,
                ));
            }
            return Ok(out);
        }
        let speed = plan.speed;
        let partner = plan.partner;
        let pname = partner_name(partner);
        let t_hertz = analytic_hertz_duration(partner, speed);
        for (k, &e) in RESTITUTIONS.iter().enumerate() {
            progress.update(
                &format!("{pname} e={e} u={speed}"),
                k as f64 / RESTITUTIONS.len() as f64,
            );
            let case = format!("{pname} e={e} u={speed}");
            let (r, _) = single_impact(
                partner,
                e,
                0.0,
                speed,
                0.0,
                dt,
                hertz,
                DampingVelocity::Predicted,
            )?;
            if e < 1.0 {
                out.measurements.push(Measurement::relative(
                    &case,
                    "restitution",
                    r.restitution,
                    e,
                    RESTITUTION_BAR_PCT,
                ));
                let (rl, _) = single_impact(
                    partner,
                    e,
                    0.0,
                    speed,
                    0.0,
                    dt,
                    hertz,
                    DampingVelocity::HalfStep,
                )?;
                let divisor = plan.divisor.unwrap_or(0.0);
                let Some(lig) = half_step_refs.iter().find(|l| {
                    l.partner == partner
                        && l.restitution_requested == e
                        && l.impact_speed == speed
                        && l.divisor == divisor
                }) else {
                    return Err(proppant::Error::Io {
                        path:
                            "reference-data/dem_contact_liggghts_half_step_restitution_computed.csv"
                                .into(),
                        detail: format!("no row for {case} at divisor {divisor} (0 = auto)"),
                    });
                };
                out.measurements.push(Measurement::relative(
                    &case,
                    HALF_STEP_METRIC,
                    rl.restitution,
                    lig.restitution,
                    HALF_STEP_BAR_PCT,
                ));
            } else {
                out.measurements.push(Measurement::relative(
                    &case,
                    "contact-duration-vs-hertz-eq-3.5",
                    r.duration,
                    t_hertz,
                    HERTZ_DURATION_BAR_PCT,
                ));
            }
            if partner == Partner::Wall && [0.051, 0.5, 0.95].contains(&e) {
                if let Some(lig) = liggghts.iter().find(|l| {
                    !l.case.contains("oblique")
                        && l.restitution_requested == e
                        && l.normal_speed == speed
                }) {
                    out.measurements.push(Measurement::relative(
                        &case,
                        "contact-duration-vs-liggghts",
                        r.duration,
                        lig.duration,
                        LIGGGHTS_BAR_PCT,
                    ));
                }
            }
        }
        if let Some(k) = plan.divisor {
            out.notes.push(format!(
                "{pname} u={speed}: dt = T_contact/{k} (T_contact = {t_hertz:.4e} s, eq 3.5, e = 1), beyond the time-step guard on purpose"
            ));
        }
        Ok(out)
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "restitution-error-vs-dt",
            "Realised restitution error against dt / T_contact (wall, u = 0.1 m/s)",
            "dt / T_contact",
            "|e_realised - e| / e",
        )
        .log_log();
        let t = analytic_hertz_duration(Partner::Wall, 0.1);
        for (metric, tag) in [
            ("restitution", "default scheme"),
            (HALF_STEP_METRIC, "half-step option (LIGGGHTS' scheme)"),
        ] {
            for e in [0.051, 0.3, 0.9] {
                let case = format!("wall e={e} u=0.1");
                let mut pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.case == case && r.metric == metric)
                    .filter_map(|r| {
                        let dt: f64 = r.resolution.strip_prefix("dt=")?.parse().ok()?;
                        // both against the requested e (the half-step rows' reference is
                        // LIGGGHTS' e, which they match to round-off)
                        let error = (r.value - e).abs() / e;
                        Some((dt / t, error.max(1e-12)))
                    })
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                if !pts.is_empty() {
                    fig.series.push(Series::new(
                        format!("e={e}, {tag}"),
                        pts,
                        if metric == "restitution" {
                            SeriesStyle::LineMarkers
                        } else {
                            SeriesStyle::Dashed
                        },
                    ));
                }
            }
        }
        vec![fig]
    }
}
