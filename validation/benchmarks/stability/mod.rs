//! `stability` (issue 18): the stiff and extreme cases, one row each, every row gated. Each
//! case is a scene file beside this one (or another benchmark's scene with a field
//! changed), built by `proppant::scene::build` and stepped by `Simulation::step` as
//! `proppant run` does. A row is either a refusal that must happen and name its limit
//! (value 1 = refused as required, reference 1, tolerance 0), a bound a quantity must stay
//! under (an `-abs` row: value, reference 0, the bound as tolerance; NaN fails), a bound a
//! quantity must reach (`-at-least` rows: the bound as reference, the shortfall as error,
//! tolerance 0) or a physics value within a stated band of an independent reference.
//!
//! Set-up, criteria, why each bound is what it is, measurements and cost:
//! `validation/benchmarks/stability/README.md`.

use std::path::PathBuf;
use std::time::Instant;

use crate::benchmarks::terminal_velocity as tv;
use crate::setups::unresolved_scene as unresolved;
use crate::{Benchmark, Measurement, Progress, Reference, Resolution, RunOutput, Tier};
use proppant::coupling::unresolved::{SuspensionDragLaw, VoidFractionScheme};
use proppant::dem::DemSystem;
use proppant::scene::schema::{
    Coupling, CouplingModel, DragExchangeName, Placement, TimeStep, VelocitySampling,
};
use proppant::scene::{Scene, Simulation};
use proppant::{Error, Result};

/// Two head-on pairs of seed Table 4.1 grains (restitution 0.5).
pub const PAIRS: &str = include_str!("dem_pairs.toml");
/// A quartz grain hitting a plane at 10 m/s.
pub const WALL_IMPACT: &str = include_str!("dem_wall_impact.toml");
/// Eight grains with e = 1 in a closed box of six planes.
pub const ELASTIC_BOX: &str = include_str!("dem_elastic_box.toml");
/// A random-dense packing at C = 0.55 compressed by a wall to C = 0.64.
pub const JAMMED: &str = include_str!("dem_jammed.toml");
/// Plane Poiseuille flow at Re 2000, CFL 0.9.
pub const SLOT: &str = include_str!("slot_re2000.toml");
/// A free resolved sphere striking a wall at St = 1000.
pub const WALL_STRIKE: &str = include_str!("resolved_wall_strike.toml");
/// Two free resolved spheres in contact.
pub const RESOLVED_PAIR: &str = include_str!("resolved_pair.toml");

/// Bar of the DEM restitution rows [%] (KE ratio against e^2, rebound speed against e).
const RESTITUTION_BAR_PCT: f64 = 0.5;
/// Bar of the closed elastic box: |KE_end / KE_0 - 1| [%] after 10^6 steps.
const ENERGY_DRIFT_BAR_PCT: f64 = 1.0;
/// DEM steps of the closed elastic box.
const ELASTIC_BOX_STEPS: u64 = 1_000_000;
/// Bar of the jammed packing: largest overlap / d.
const OVERLAP_BAR: f64 = 0.1;
/// Jammed packing: a quasi-static compression moves no grain faster than this many times
/// the wall's speed (rearrangement snaps included).
const JAMMED_SPEED_BAR: f64 = 10.0;
/// Jammed packing: the run stops once a grain runs at this many times the wall's speed.
const JAMMED_RUNAWAY: f64 = 1000.0;
/// The largest solid fraction `random-dense` accepts (src/scene/packing.rs).
const DENSE_LIMIT: f64 = 0.58;
/// Concentrations of the dense suspension (the seed's 10-50 % and the packing's limit).
/// (58 % is the packing's limit; 0.579 keeps the rounded particle count under it.)
const CONCENTRATIONS: [f64; 4] = [0.10, 0.30, 0.50, DENSE_LIMIT - 1e-3];
/// Courant number of the dense suspensions' CFD step: the CFL limit (eq 3.9, CFL <= 1).
const SUSPENSION_CFL: f64 = 1.0;
/// CFD steps of each dense suspension (at the CFL step an unstable exchange grows by
/// orders of magnitude per step; three steps are 0.13 s, a box height of settling at C = 10 %).
const SUSPENSION_CFD_STEPS: usize = 3;
/// Seed schemes at x/d = 1 (centre, divided): the final speed must overestimate eqs 1.1-1.3
/// by at least terminal-velocity's bar for that mesh (FINE_TOLERANCE_PCT, 3 %) [%].
const OVERESTIMATE_MIN_PCT: f64 = 3.0;
/// Seed schemes at x/d = 1: the relative standard deviation over the last half must reach
/// terminal-velocity's stability bar (STABILITY_TOLERANCE_PCT, 1 %) [%].
const OSCILLATION_MIN_PCT: f64 = 1.0;
/// Smoothed scheme at x/d = 1: its peak above its final speed must stay below this [%].
const SMOOTHED_OVERSHOOT_MAX_PCT: f64 = 1.0;
/// Steps of the slot flow at CFL 0.9.
const SLOT_STEPS: usize = 2000;
/// Free-sphere density ratio limit of the resolved coupling (src/coupling/resolved/free.rs).
const DENSITY_RATIO_LIMIT: f64 = proppant::coupling::resolved::free::MIN_DENSITY_RATIO;
/// Bar of the wall strike at St = 1000: e_wet within this of Legendre et al.'s [%].
const WET_RESTITUTION_BAR_PCT: f64 = 10.0;
/// CFD steps of the wall strike and of the resolved pair.
const STRIKE_CFD_STEPS: usize = 40;
const PAIR_CFD_STEPS: usize = 100;
/// Bound of the resolved pair: max speed / the single sphere's Stokes speed.
const PAIR_SPEED_BAR: f64 = 1.5;

fn path(file: &str) -> PathBuf {
    crate::repository_root()
        .join("validation/benchmarks/stability")
        .join(file)
}

fn parse(text: &str, file: &str) -> Result<Scene> {
    Scene::from_toml_str(text, &path(file).display().to_string())
}

fn build(scene: &Scene, file: &str) -> Result<Simulation> {
    proppant::scene::build(scene, &path(file))
}

fn dem(sim: &Simulation) -> Result<&DemSystem> {
    sim.dem()
        .ok_or_else(|| Error::Fault("a stability scene has particles".into()))
}

/// Pass/fail row: value 1 when `ok`, against 1 with tolerance 0.
fn check(case: &str, metric: &str, ok: bool) -> Measurement {
    Measurement::absolute(case, metric, if ok { 1.0 } else { 0.0 }, 1.0, 0.0)
}

/// A non-negative quantity that must stay at or below `bound` (NaN fails).
fn at_most(case: &str, metric: &str, value: f64, bound: f64) -> Measurement {
    Measurement::absolute(case, metric, value, 0.0, bound)
}

/// A quantity that must reach `bound`: the shortfall is the error, tolerance 0.
fn at_least(case: &str, metric: &str, value: f64, bound: f64) -> Measurement {
    Measurement {
        case: case.to_string(),
        metric: metric.to_string(),
        value,
        reference: bound,
        error_pct: if value.is_nan() {
            f64::NAN
        } else {
            (bound - value).max(0.0)
        },
        tolerance_pct: 0.0,
        wall_s: None,
    }
}

/// Whether `result` is an error whose message holds every one of `words`; the message.
fn refused_naming(result: &Result<()>, words: &[&str]) -> (bool, String) {
    match result {
        Ok(()) => (false, "accepted".to_string()),
        Err(e) => {
            let msg = e.to_string();
            (words.iter().all(|w| msg.contains(w)), msg)
        }
    }
}

/// The bound a CFL refusal names ("allowed <= <number> s").
fn named_bound(message: &str) -> Option<f64> {
    let label = "<= ";
    let rest = &message[message.find(label)? + label.len()..];
    rest.split_whitespace().next()?.parse().ok()
}

/// Kinetic energy, translational plus rotational [J].
fn kinetic_energy(d: &DemSystem) -> f64 {
    let p = d.particles();
    p.kinetic_energy_translational() + p.kinetic_energy_rotational()
}

/// Whether every particle position and velocity is finite.
fn finite_state(d: &DemSystem) -> bool {
    let p = d.particles();
    p.position
        .iter()
        .chain(&p.velocity)
        .chain(&p.angular_velocity)
        .all(|v| v.iter().all(|x| x.is_finite()))
}

/// Step `sim` until its time reaches `end` (at most `max_steps` steps).
fn run_to(sim: &mut Simulation, end: f64, max_steps: u64) -> Result<()> {
    let mut n = 0;
    while sim.time() < end * (1.0 - 1e-12) {
        sim.step()?;
        n += 1;
        if n > max_steps {
            return Err(Error::Numerical {
                context: "stability".into(),
                detail: format!("{end} s not reached in {max_steps} steps"),
            });
        }
    }
    Ok(())
}

/// The pairs scene with the DEM step of `dt` (None: the guard's auto step).
fn pairs_scene(dt: Option<f64>) -> Result<Scene> {
    let mut s = parse(PAIRS, "dem_pairs.toml")?;
    if let Some(dt) = dt {
        s.time.dem_dt = TimeStep::Fixed(dt);
    }
    Ok(s)
}

/// Run the pairs scene to its end: KE after / KE before (head-on, frictionless: e^2).
fn pairs_energy_ratio(s: &Scene) -> Result<f64> {
    let mut sim = build(s, "dem_pairs.toml")?;
    let before = kinetic_energy(dem(&sim)?);
    run_to(&mut sim, s.time.end, 10_000_000)?;
    let d = dem(&sim)?;
    Ok(if finite_state(d) {
        kinetic_energy(d) / before
    } else {
        f64::NAN
    })
}

/// Whether any two grains or a grain and a box face of edge `side` touch.
fn any_contact(d: &DemSystem, side: f64) -> bool {
    let p = d.particles();
    let n = p.len();
    for i in 0..n {
        let (x, r) = (p.position[i], p.radius[i]);
        if x.iter().any(|c| c - r < 0.0 || c + r > side) {
            return true;
        }
        for j in i + 1..n {
            let dist2: f64 = (0..3).map(|k| (x[k] - p.position[j][k]).powi(2)).sum();
            if dist2 < (r + p.radius[j]).powi(2) {
                return true;
            }
        }
    }
    false
}

/// Largest overlap / d in the jammed box: pairs and the six walls, the top at `top` [m].
fn max_overlap_fraction(d: &DemSystem, side: f64, top: f64) -> f64 {
    let p = d.particles();
    let n = p.len();
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let (x, r) = (p.position[i], p.radius[i]);
        let walls = [
            r - x[0],
            x[0] + r - side,
            r - x[1],
            x[1] + r - side,
            r - x[2],
            x[2] + r - top,
        ];
        for w in walls {
            worst = worst.max(w / (2.0 * r));
        }
        for j in i + 1..n {
            let dist = (0..3)
                .map(|k| (x[k] - p.position[j][k]).powi(2))
                .sum::<f64>()
                .sqrt();
            worst = worst.max((r + p.radius[j] - dist) / (r + p.radius[j]));
        }
    }
    worst
}

/// The DEM cases.
fn dem_cases(out: &mut RunOutput, progress: &dyn Progress) -> Result<()> {
    // 1. dt at 0.99 and 1.01 of the guard's limit (of the initial state: impact speed 2 x 0.5
    // m/s, the pairs' R* = r/2, m* = m/2)
    let started = Instant::now();
    progress.update("dem dt limit", 0.0);
    let limit = dem(&build(&pairs_scene(None)?, "dem_pairs.toml")?)?
        .time_step_limits()
        .max_dt;
    let below = pairs_energy_ratio(&pairs_scene(Some(0.99 * limit))?);
    let ok_below = matches!(below, Ok(r) if r.is_finite());
    out.measurements.push(
        check(
            "dem dt = 0.99 x guard limit",
            "accepted-and-finite (1 = yes)",
            ok_below,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "dem dt = 0.99 x the guard's limit {limit:.4e} s: {}",
        match &below {
            Ok(r) => format!("ran, KE ratio {r:.6} (e^2 = 0.25)"),
            Err(e) => format!("failed: {e}"),
        }
    ));
    let started = Instant::now();
    let above = {
        let s = pairs_scene(Some(1.01 * limit))?;
        build(&s, "dem_pairs.toml").and_then(|mut sim| run_to(&mut sim, s.time.end, 10_000_000))
    };
    let (ok, msg) = refused_naming(
        &above,
        &["dem.time_step", "T_Rayleigh", &format!("{limit:e}")],
    );
    out.measurements.push(
        check(
            "dem dt = 1.01 x guard limit",
            "refused-naming-dem.time_step-and-limit (1 = yes)",
            ok,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes
        .push(format!("dem dt = 1.01 x the guard's limit: {msg}"));

    // 2-3. quartz stiffness and a density of 2e5 kg/m^3 with the auto step
    type Stiffen = fn(&mut Scene);
    let stiff_cases: [(&str, &str, Stiffen); 2] = [
        ("dem quartz E = 7e10 Pa, auto dt", "dem quartz", |s| {
            s.materials[0].youngs_modulus = 7e10
        }),
        (
            "dem density = 2e5 kg/m^3, auto dt",
            "dem density 2e5",
            |s| s.materials[0].density = 2e5,
        ),
    ];
    for (case, label, stiffen) in stiff_cases {
        let started = Instant::now();
        progress.update(label, 0.0);
        let mut s = pairs_scene(None)?;
        stiffen(&mut s);
        let ratio = pairs_energy_ratio(&s)?;
        out.measurements.push(
            Measurement::relative(
                case,
                "ke-after-over-before (ref e^2)",
                ratio,
                0.25,
                RESTITUTION_BAR_PCT,
            )
            .with_wall_s(started.elapsed().as_secs_f64()),
        );
    }

    // 4. impact at 10 m/s on a plane (quartz)
    let started = Instant::now();
    progress.update("dem impact 10 m/s", 0.0);
    let s = parse(WALL_IMPACT, "dem_wall_impact.toml")?;
    let mut sim = build(&s, "dem_wall_impact.toml")?;
    let v0 = -dem(&sim)?.particles().velocity[0][2];
    run_to(&mut sim, s.time.end, 10_000_000)?;
    let d = dem(&sim)?;
    let e = if finite_state(d) {
        d.particles().velocity[0][2] / v0
    } else {
        f64::NAN
    };
    out.measurements.push(
        Measurement::relative(
            "dem quartz impact on a plane at 10 m/s, auto dt",
            "restitution (ref: the set e)",
            e,
            s.materials[0].restitution,
            RESTITUTION_BAR_PCT,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );

    // 5. 10^6 steps of a closed elastic box
    let started = Instant::now();
    progress.update("dem elastic box", 0.0);
    let s = parse(ELASTIC_BOX, "dem_elastic_box.toml")?;
    let side = s.domain.size[0];
    let mut sim = build(&s, "dem_elastic_box.toml")?;
    let before = kinetic_energy(dem(&sim)?);
    sim.run_steps(ELASTIC_BOX_STEPS)?;
    // then on to the first contact-free state (no elastic energy stored)
    let mut extra = 0;
    while any_contact(dem(&sim)?, side) && extra < 100_000 {
        sim.step()?;
        extra += 1;
    }
    let d = dem(&sim)?;
    let drift = if finite_state(d) && !any_contact(d, side) {
        100.0 * (kinetic_energy(d) / before - 1.0).abs()
    } else {
        f64::NAN
    };
    out.measurements.push(
        at_most(
            "dem closed elastic box e = 1, 10^6 steps",
            "energy-drift-pct-abs",
            drift,
            ENERGY_DRIFT_BAR_PCT,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "dem closed elastic box: {} steps ({ELASTIC_BOX_STEPS} + {extra} to a contact-free \
         state), {:.4} s simulated, final dt {:.4e} s, |KE_end/KE_0 - 1| = {drift:.3e} %",
        sim.steps(),
        sim.time(),
        sim.dt()
    ));

    // 6. jammed packing compressed by a wall to C = 0.64
    let started = Instant::now();
    progress.update("dem jammed packing", 0.0);
    let s = parse(JAMMED, "dem_jammed.toml")?;
    let side = s.domain.size[0];
    let wall_speed = match s.walls.last() {
        Some(proppant::scene::schema::Wall::Plane { velocity, .. }) => velocity[2],
        _ => 0.0,
    };
    let mut sim = build(&s, "dem_jammed.toml")?;
    // step to the end, or stop once a grain runs at JAMMED_RUNAWAY x the wall's speed
    let mut peak: f64 = 0.0;
    while sim.time() < s.time.end * (1.0 - 1e-12) && peak <= JAMMED_RUNAWAY * wall_speed.abs() {
        sim.step()?;
        for v in &dem(&sim)?.particles().velocity {
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            peak = if speed.is_finite() {
                peak.max(speed)
            } else {
                f64::INFINITY
            };
        }
    }
    let d = dem(&sim)?;
    let top = side + wall_speed * sim.time();
    let n = d.particles().len();
    let solid: f64 = d
        .particles()
        .radius
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    let c = solid / (side * side * top);
    let overlap = if finite_state(d) {
        max_overlap_fraction(d, side, top)
    } else {
        f64::NAN
    };
    out.measurements.push(
        at_most(
            "dem jammed packing compressed to C = 0.64",
            "peak-speed-over-wall-speed-abs",
            peak / wall_speed.abs(),
            JAMMED_SPEED_BAR,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.measurements.push(
        at_most(
            "dem jammed packing compressed to C = 0.64",
            "max-overlap-over-d-abs",
            overlap,
            OVERLAP_BAR,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "dem jammed packing: {n} grains, stopped at t = {:.4e} s of {:.4e} s, C = {c:.4} there \
         ({} steps, final dt {:.4e} s), peak grain speed {peak:.4e} m/s, largest overlap \
         {overlap:.4e} d",
        sim.time(),
        s.time.end,
        sim.steps(),
        sim.dt()
    ));
    Ok(())
}

/// The sludge-line suspension at concentration `c` (random-dense), the scene's DEM step,
/// `interval` DEM steps per CFD step and the drag exchange `exchange`.
fn suspension_scene(c: f64, interval: usize, exchange: DragExchangeName) -> Result<Scene> {
    let mut s = unresolved::parse(
        crate::benchmarks::sludge_line::SCENE,
        crate::benchmarks::sludge_line::SCENE_FILE,
    )?;
    let group = s
        .particles
        .first_mut()
        .ok_or_else(|| Error::Fault("the sludge-line scene has particles".into()))?;
    group.placement = Placement::RandomDense;
    group.volume_fraction = Some(c);
    s.time.cfl = SUSPENSION_CFL;
    if let Coupling::Unresolved {
        interval: i,
        drag_exchange,
        ..
    } = unresolved::unresolved_section(&mut s)?
    {
        *i = interval;
        *drag_exchange = exchange;
    }
    Ok(s)
}

/// The dense suspension at `c` with the semi-implicit exchange and `interval` DEM steps per
/// CFD step, run for [`SUSPENSION_CFD_STEPS`]: (mean particle speed / `v_t`, NaN if any
/// particle or fluid value is not finite; the number of grains).
fn suspension_run(c: f64, interval: usize, v_t: f64) -> Result<(f64, f64)> {
    let file = crate::benchmarks::sludge_line::SCENE_FILE;
    let s = suspension_scene(c, interval, DragExchangeName::SemiImplicit)?;
    let mut sim = unresolved::build(&s, file)?;
    for _ in 0..SUSPENSION_CFD_STEPS {
        sim.step()?;
    }
    let d = dem(&sim)?;
    let v = &d.particles().velocity;
    let mean_speed = v
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .sum::<f64>()
        / v.len().max(1) as f64;
    let fluid = sim
        .fluid()
        .ok_or_else(|| Error::Fault("an unresolved scene has a fluid".into()))?;
    let fluid_finite =
        (0..fluid.grid().cells()).all(|k| fluid.cell_velocity(k).iter().all(|x| x.is_finite()));
    let ratio = if finite_state(d) && fluid_finite {
        mean_speed / v_t
    } else {
        f64::NAN
    };
    Ok((ratio, v.len() as f64))
}

/// The unresolved cases.
fn unresolved_cases(out: &mut RunOutput, progress: &dyn Progress) -> Result<()> {
    let file = crate::benchmarks::sludge_line::SCENE_FILE;
    let base = unresolved::parse(crate::benchmarks::sludge_line::SCENE, file)?;
    let dem_dt = match base.time.dem_dt {
        TimeStep::Fixed(dt) => dt,
        TimeStep::Auto(_) => 2e-6,
    };
    // independent bound: one grain's terminal speed, eqs 1.1-1.3 (Dalla Valle C_D)
    let v_t = proppant::correlations::terminal_velocity(
        &unresolved::settling_sphere(&base)?,
        proppant::correlations::SingleSphereDrag::DallaValle,
    )?;
    let mut mean_speeds = Vec::with_capacity(CONCENTRATIONS.len());
    let mut suspension_wall_s = 0.0;
    for c in CONCENTRATIONS {
        let pct = (100.0 * c).round();
        let started = Instant::now();
        progress.update(&format!("suspension C = {pct} %"), 0.0);
        // the largest CFD step the CFL limit allows: the fluid solver's own bound at CFL 1
        // (stable_dt: CFL h / u and sqrt(CFL h / a), a = |g| + the coupling's sources) of
        // the built scene; it falls as the grains start to move, so a run the fluid refuses
        // mid-way is rerun at the bound its refusal names (up to 6 runs)
        let probe = unresolved::build(
            &suspension_scene(c, 1, DragExchangeName::SemiImplicit)?,
            file,
        )?;
        let mut limit = probe
            .fluid()
            .ok_or_else(|| Error::Fault("an unresolved scene has a fluid".into()))?
            .stable_dt(SUSPENSION_CFL);
        drop(probe);
        let mut interval = ((limit / dem_dt).floor() as usize).max(1);
        let mut tries = 0;
        let run = loop {
            tries += 1;
            let run = suspension_run(c, interval, v_t);
            let lower = match &run {
                Err(e) => named_bound(&e.to_string()).filter(|t| *t < limit),
                Ok(_) => None,
            };
            match lower {
                Some(t) if tries < 6 => {
                    limit = t;
                    interval = ((limit / dem_dt).floor() as usize).max(1);
                }
                _ => break run,
            }
        };
        // what `proppant check` says of the scene at that step
        let verdict = proppant::scene::check(
            &suspension_scene(c, interval, DragExchangeName::SemiImplicit)?,
            file,
        )?
        .cfd_step
        .map(|s| s.limited_by)
        .unwrap_or_default();
        let cfd_dt = interval as f64 * dem_dt;
        let case = format!("unresolved C = {pct} % semi-implicit at the CFL-1 step");
        let (ratio, n) = match &run {
            Ok(r) => *r,
            Err(_) => (f64::NAN, 0.0),
        };
        out.measurements.push(
            at_most(&case, "mean-speed-over-terminal-speed-abs", ratio, 1.0)
                .with_wall_s(started.elapsed().as_secs_f64()),
        );
        mean_speeds.push(ratio);
        suspension_wall_s += started.elapsed().as_secs_f64();
        out.notes.push(format!(
            "unresolved C = {pct} %: CFD step {interval} x {dem_dt:e} s = {cfd_dt:.4e} s (the \
             fluid's CFL-{SUSPENSION_CFL} bound {limit:.4e} s, {tries} run(s); proppant check: \
             {verdict}), {n} grains, {SUSPENSION_CFD_STEPS} CFD steps: {}",
            match &run {
                Ok((r, _)) => format!(
                    "mean speed {:.4e} m/s = {r:.4} v_t (v_t = {v_t:.4e} m/s)",
                    r * v_t
                ),
                Err(e) => format!("failed: {e}"),
            }
        ));
        // the explicit exchange at the same step: refused, naming its exchange time
        let started = Instant::now();
        // (built and run for the same CFD steps: the exchange time, too, falls once the
        // grains move)
        let explicit = suspension_scene(c, interval, DragExchangeName::Explicit).and_then(|s| {
            let mut sim = unresolved::build(&s, file)?;
            sim.run_steps(SUSPENSION_CFD_STEPS as u64)
        });
        let (ok, msg) = refused_naming(
            &explicit,
            &["explicit drag exchange time", "particle response time"],
        );
        out.measurements.push(
            check(
                &format!("unresolved C = {pct} % explicit at the same step"),
                "refused-naming-exchange-time (1 = yes)",
                ok,
            )
            .with_wall_s(started.elapsed().as_secs_f64()),
        );
        out.notes.push(format!(
            "unresolved C = {pct} % explicit at {cfd_dt:.4e} s: {msg}"
        ));
    }

    // Richardson-Zaki's trend (seed eq 4.1): the denser suspension settles slower
    let falling = mean_speeds.windows(2).all(|w| w[1] < w[0]);
    out.measurements.push(
        check(
            "unresolved C = 10-58 % semi-implicit at the CFL-1 step",
            "mean-speed-falls-with-concentration (1 = yes)",
            falling,
        )
        .with_wall_s(suspension_wall_s),
    );
    out.notes.push(format!(
        "unresolved C = 10-58 %: mean speed / v_t {:?} (Richardson-Zaki: falling with C)",
        mean_speeds
            .iter()
            .map(|r| format!("{r:.4}"))
            .collect::<Vec<_>>()
    ));

    // x/d = 1 for each void-fraction scheme (Model A, Di Felice, each scheme's own sampling)
    let v_ref = tv::reference_terminal_velocity()?;
    for (scheme, sampling, name) in [
        (
            VoidFractionScheme::Centre,
            VelocitySampling::Kernel,
            "centre",
        ),
        (
            VoidFractionScheme::Divided,
            VelocitySampling::Cell,
            "divided",
        ),
        (
            VoidFractionScheme::smoothed(),
            VelocitySampling::Kernel,
            "smoothed",
        ),
    ] {
        let started = Instant::now();
        let case_name = format!("unresolved x/d = 1 {name}");
        progress.update(&case_name, 0.0);
        let case = tv::Case {
            model: CouplingModel::A,
            drag: SuspensionDragLaw::DiFelice,
            scheme,
            sampling,
        };
        let controls = tv::SettlingControls::quick();
        let s = tv::settling_scene(1.0, &case, controls)?;
        let run = tv::settle(&s, controls.stop_height, progress, &case_name)?;
        let peak = run.speed.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let finite = run.speed.iter().all(|v| v.is_finite());
        let overshoot = if finite {
            100.0 * (peak / run.mean_speed - 1.0)
        } else {
            f64::NAN
        };
        let wall = started.elapsed().as_secs_f64();
        let oscillation = 100.0 * run.relative_std;
        let overestimate = 100.0 * (run.mean_speed / v_ref - 1.0);
        match name {
            "smoothed" => out.measurements.push(
                at_most(
                    &case_name,
                    "peak-over-final-speed-pct-abs",
                    overshoot,
                    SMOOTHED_OVERSHOOT_MAX_PCT,
                )
                .with_wall_s(wall),
            ),
            _ => {
                out.measurements.push(
                    at_least(
                        &case_name,
                        "final-speed-above-reference-pct-at-least",
                        overestimate,
                        OVERESTIMATE_MIN_PCT,
                    )
                    .with_wall_s(wall),
                );
                out.measurements.push(
                    at_least(
                        &case_name,
                        "relative-std-pct-at-least",
                        oscillation,
                        OSCILLATION_MIN_PCT,
                    )
                    .with_wall_s(wall),
                );
            }
        }
        out.notes.push(format!(
            "unresolved x/d = 1 {name}: peak {peak:.5} m/s, final (last-half mean) {:.5} m/s \
             ({:+.2} % against eqs 1.1-1.3's {v_ref:.5} m/s), peak {overshoot:.2} % above \
             the final speed, relative std {oscillation:.3} %",
            run.mean_speed,
            100.0 * (run.mean_speed / v_ref - 1.0)
        ));
    }
    Ok(())
}

/// The fluid cases.
fn fluid_cases(out: &mut RunOutput, progress: &dyn Progress) -> Result<()> {
    let file = "slot_re2000.toml";
    let started = Instant::now();
    progress.update("fluid slot Re 2000", 0.0);
    let s = parse(SLOT, file)?;
    let u_mean = s
        .fluid
        .as_ref()
        .and_then(|f| f.mean_velocity)
        .map_or(f64::NAN, |u| u[0]);
    let run = (|| -> Result<(f64, f64)> {
        let mut sim = build(&s, file)?;
        let mut cfl: f64 = 0.0;
        for _ in 0..SLOT_STEPS {
            sim.step()?;
            cfl = cfl.max(sim.last_fluid_step().map_or(f64::NAN, |r| r.cfl));
        }
        let f = sim
            .fluid()
            .ok_or_else(|| Error::Fault("a fluid scene".into()))?;
        let mut peak: f64 = 0.0;
        let mut finite = true;
        for c in 0..f.grid().cells() {
            let u = f.cell_velocity(c);
            finite &= u.iter().all(|x| x.is_finite());
            peak = peak.max((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt());
        }
        // the laminar slot's largest speed is 1.5 u_mean (plane Poiseuille); a developing
        // profile from plug flow stays below it
        Ok((
            if finite {
                peak / (1.5 * u_mean)
            } else {
                f64::NAN
            },
            cfl,
        ))
    })();
    let (ratio, cfl) = match &run {
        Ok(r) => *r,
        Err(_) => (f64::NAN, f64::NAN),
    };
    out.measurements.push(
        at_most(
            "fluid slot Re 2000 at CFL 0.9",
            "peak-speed-over-1.5-u_mean-abs",
            ratio,
            1.0,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "fluid slot Re 2000, CFL 0.9: {}",
        match &run {
            Ok(_) => format!(
                "{SLOT_STEPS} steps, largest step Courant number {cfl:.4}, peak speed \
                 {ratio:.4} x 1.5 u_mean"
            ),
            Err(e) => format!("failed: {e}"),
        }
    ));

    let started = Instant::now();
    let mut s11 = s.clone();
    s11.time.cfl = 1.1;
    let result = build(&s11, file).and_then(|mut sim| sim.step());
    let (ok, msg) = refused_naming(&result, &["time.cfl"]);
    out.measurements.push(
        check(
            "fluid slot Re 2000 at CFL 1.1",
            "refused-naming-time.cfl (1 = yes)",
            ok,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!("fluid slot, time.cfl = 1.1: {msg}"));

    let started = Instant::now();
    let mut s1 = s.clone();
    s1.time.cfl = 1.0;
    let limit = build(&s1, file)?
        .fluid()
        .map_or(f64::NAN, |f| f.stable_dt(1.0));
    s1.time.cfd_dt = TimeStep::Fixed(1.1 * limit);
    let result = build(&s1, file).and_then(|mut sim| sim.step());
    let (ok, msg) = refused_naming(&result, &["CFL bound"]);
    out.measurements.push(
        check(
            "fluid slot Re 2000 fixed step 1.1 x the CFL-1 step",
            "refused-naming-the-cfl-bound (1 = yes)",
            ok,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "fluid slot, time.cfd_dt = 1.1 x {limit:.4e} s at CFL 1: {msg}"
    ));
    Ok(())
}

/// The resolved cases.
fn resolved_cases(out: &mut RunOutput, progress: &dyn Progress) -> Result<()> {
    let file = "resolved_wall_strike.toml";
    // free spheres at the fluid's density and at the lowest ratio the scheme supports: they
    // run toward the wall and may not gain speed; below the limit: refused with it named
    for density in [1000.0, 1000.0 * DENSITY_RATIO_LIMIT] {
        let started = Instant::now();
        let mut s = parse(WALL_STRIKE, file)?;
        s.materials[0].density = density;
        // a lighter sphere has a shorter contact: 5e-7 s is within the guard's limit at 500
        s.time.dem_dt = TimeStep::Fixed(5e-7);
        let release = s.particles[0].velocity[2].abs();
        let mut sim = build(&s, file)?;
        let mut peak: f64 = 0.0;
        let mut finite = true;
        // the same CFD time as the St = 1000 strike (half the DEM step, twice the steps)
        for _ in 0..2 * STRIKE_CFD_STEPS {
            sim.step()?;
            let d = dem(&sim)?;
            finite &= finite_state(d);
            let v = d.particles().velocity[0];
            peak = peak.max((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
        }
        let ratio = density / 1000.0;
        let value = if finite { peak / release } else { f64::NAN };
        out.measurements.push(
            at_most(
                &format!("resolved free sphere density ratio {ratio} released toward a wall"),
                "peak-speed-over-release-speed-abs",
                value,
                1.0,
            )
            .with_wall_s(started.elapsed().as_secs_f64()),
        );
        out.notes.push(format!(
            "resolved density ratio {ratio}: released at {release:.4} m/s, peak speed after \
             the first step {peak:.4e} m/s ({value:.4} x), {:.3e} s",
            sim.time()
        ));
    }
    {
        let started = Instant::now();
        let mut s = parse(WALL_STRIKE, file)?;
        let density = 0.8 * DENSITY_RATIO_LIMIT * 1000.0;
        s.materials[0].density = density;
        s.time.dem_dt = TimeStep::Fixed(5e-7);
        let result = build(&s, file).and_then(|mut sim| sim.step());
        let (ok, msg) = refused_naming(&result, &[&format!(">= {DENSITY_RATIO_LIMIT}")]);
        // (named to two decimals: 0.8 x 0.75 is 0.6000000000000001 in binary)
        let ratio = format!("{:.2}", density / 1000.0);
        out.measurements.push(
            check(
                &format!("resolved free sphere density ratio {ratio}"),
                &format!("refused-naming-the-limit-{DENSITY_RATIO_LIMIT} (1 = yes)"),
                ok,
            )
            .with_wall_s(started.elapsed().as_secs_f64()),
        );
        out.notes
            .push(format!("resolved density ratio {ratio}: {msg}"));
    }

    // a sphere striking a wall at St = 1000
    let started = Instant::now();
    progress.update("resolved wall strike", 0.0);
    let s = parse(WALL_STRIKE, file)?;
    let mut sim = build(&s, file)?;
    let r = 0.5 * s.particles[0].diameter.unwrap_or(5e-4);
    let rho_p = s.materials[0].density;
    let (rho_f, mu) = s
        .fluid
        .as_ref()
        .map_or((f64::NAN, f64::NAN), |f| (f.density, f.viscosity));
    let mut impact_speed = f64::NAN;
    let mut touched = false;
    let mut rebound: f64 = 0.0;
    let mut finite = true;
    for k in 0..STRIKE_CFD_STEPS {
        let before = dem(&sim)?.particles().velocity[0][2];
        sim.step()?;
        let d = dem(&sim)?;
        finite &= finite_state(d);
        let p = d.particles();
        let gap = p.position[0][2] - r;
        if !touched && gap <= 0.0 {
            touched = true;
            impact_speed = -before;
        }
        if touched {
            rebound = rebound.max(p.velocity[0][2]);
        }
        progress.update("resolved wall strike", k as f64 / STRIKE_CFD_STEPS as f64);
    }
    // Stokes number of the impact, St = rho_p U d / (9 mu) (Joseph et al. 2001)
    let stokes = rho_p * impact_speed * 2.0 * r / (9.0 * mu);
    // wet restitution e_wet = e_dry exp(-35 / St) (Legendre et al. 2006, Chem. Eng. Sci.
    // 61, eq 13 with beta = 35)
    let reference = s.materials[0].restitution * (-35.0 / stokes).exp();
    let e = if finite && touched {
        rebound / impact_speed
    } else {
        f64::NAN
    };
    out.measurements.push(
        Measurement::relative(
            "resolved sphere released at St = 1000 toward a wall",
            "wet-restitution (ref Legendre 2006)",
            e,
            reference,
            WET_RESTITUTION_BAR_PCT,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "resolved wall strike: released at {:.4} m/s, impact speed {impact_speed:.4} m/s \
         (St {stokes:.0}, density ratio {:.2}), rebound {rebound:.4} m/s, e_wet {e:.4} \
         against {reference:.4}",
        -s.particles[0].velocity[2],
        rho_p / rho_f
    ));

    // two spheres in contact inside one cell layer
    let file = "resolved_pair.toml";
    let started = Instant::now();
    progress.update("resolved pair", 0.0);
    let s = parse(RESOLVED_PAIR, file)?;
    let mut sim = build(&s, file)?;
    let (rho_f, mu) = s
        .fluid
        .as_ref()
        .map_or((f64::NAN, f64::NAN), |f| (f.density, f.viscosity));
    let d_p = s.particles[0].diameter.unwrap_or(5e-4);
    // Stokes' terminal speed (rho_p - rho_f) g d^2 / (18 mu) (seed section 2.1.1)
    let v_stokes = (s.materials[0].density - rho_f) * 9.81 * d_p * d_p / (18.0 * mu);
    let mut peak: f64 = 0.0;
    let mut finite = true;
    for k in 0..PAIR_CFD_STEPS {
        sim.step()?;
        let d = dem(&sim)?;
        finite &= finite_state(d);
        for v in &d.particles().velocity {
            peak = peak.max((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
        }
        progress.update("resolved pair", k as f64 / PAIR_CFD_STEPS as f64);
    }
    let ratio = if finite { peak / v_stokes } else { f64::NAN };
    let p = dem(&sim)?.particles();
    let gap = (0..3)
        .map(|k| (p.position[0][k] - p.position[1][k]).powi(2))
        .sum::<f64>()
        .sqrt()
        - d_p;
    out.measurements.push(
        at_most(
            "resolved pair in contact inside one cell layer",
            "peak-speed-over-stokes-speed-abs",
            ratio,
            PAIR_SPEED_BAR,
        )
        .with_wall_s(started.elapsed().as_secs_f64()),
    );
    out.notes.push(format!(
        "resolved pair: {PAIR_CFD_STEPS} CFD steps ({:.3e} s), peak speed {peak:.4e} m/s = \
         {ratio:.4} x Stokes {v_stokes:.4e} m/s, final surface gap {gap:.3e} m",
        sim.time()
    ));
    Ok(())
}

/// `stability`.
pub struct Stability;

impl Benchmark for Stability {
    fn name(&self) -> &'static str {
        "stability"
    }
    fn seed_section(&self) -> &'static str {
        "issue 18 (extreme cases); 4.2.2.1 Fig 4.1 (x/d = 1)"
    }
    fn description(&self) -> &'static str {
        "Stiff and extreme cases, one gated row each, every case a scene run through the \
         scene driver: DEM steps at 0.99 / 1.01 of the guard's limit (accepted / refused \
         naming it), quartz stiffness and a density of 2e5 kg/m^3 with the auto step (head-on \
         pairs: KE ratio e^2), a quartz grain on a plane at 10 m/s (restitution), 10^6 steps \
         of a closed elastic box (energy drift), a random-dense packing compressed by a wall \
         to C = 0.64 (largest overlap); the unresolved dense suspension at C = 10-58 % with \
         the semi-implicit drag exchange at the CFL-1 fluid step (bounded) and \
         the explicit exchange at the same step (refused naming its exchange time), the \
         single settling particle at x/d = 1 with the centre and divided schemes (the seed's \
         Fig 4.1 overshoot and oscillation reproduced) and the smoothed scheme (no \
         overshoot); a slot flow at Re 2000 at CFL 0.9 (bounded) and 1.1 (refused); free \
         resolved spheres at density ratios 1 and 0.75 (no speed gained) and 0.6 (refused), striking a wall at \
         St = 1000 (wet restitution) and in contact inside one cell layer (bounded)."
    }
    fn references(&self) -> Vec<Reference> {
        vec![
            Reference::new(
                "Hertz-Mindlin restitution e (head-on, frictionless: KE ratio e^2)",
                "definition of the restitution coefficient the contact law is set to (closed form)",
            ),
            Reference::new(
                "Dalla Valle terminal velocity, seed eqs 1.1-1.3",
                "closed form (proppant::correlations::terminal_velocity)",
            ),
            Reference::new(
                "Yamashiro (2021) Fig 4.1: x_cfd/d = 1.0 overestimates and oscillates",
                "seed dissertation, section 4.2.2.1 (printed, qualitative)",
            ),
            Reference::new(
                "Plane Poiseuille peak 1.5 u_mean",
                "closed form (laminar slot flow)",
            ),
            Reference::new(
                "Legendre et al. (2006) e_wet / e_dry = exp(-35 / St)",
                "Chem. Eng. Sci. 61, 3543-3549 (printed correlation)",
            ),
            Reference::new(
                "Stokes terminal speed (rho_p - rho_f) g d^2 / (18 mu)",
                "closed form (seed section 2.1.1)",
            ),
        ]
    }
    fn resolutions(&self, _tier: Tier) -> Vec<Resolution> {
        // one set of cases, the same in both tiers
        vec![Resolution::new("cases", 1.0)]
    }
    fn run(
        &self,
        _tier: Tier,
        _resolution: &Resolution,
        progress: &dyn Progress,
    ) -> Result<RunOutput> {
        let mut out = RunOutput::default();
        type Group = fn(&mut RunOutput, &dyn Progress) -> Result<()>;
        let groups: [(&str, Group); 4] = [
            ("dem", dem_cases),
            ("unresolved", unresolved_cases),
            ("fluid", fluid_cases),
            ("resolved", resolved_cases),
        ];
        for (name, group) in groups {
            // a group that stops on an error leaves a failed row (and the others still run)
            let started = Instant::now();
            if let Err(e) = group(&mut out, progress) {
                out.measurements.push(
                    check(
                        &format!("{name} cases"),
                        "ran-without-error (1 = yes)",
                        false,
                    )
                    .with_wall_s(started.elapsed().as_secs_f64()),
                );
                out.notes.push(format!("{name} cases stopped: {e}"));
            }
        }
        Ok(out)
    }
}
