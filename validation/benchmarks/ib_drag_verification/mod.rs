//! `ib-drag-verification` (seed section 3.1.4, eqs 3.24-3.34: verification of the resolved
//! coupling): drag on fixed resolved spheres in a simple-cubic periodic array at Stokes flow
//! against Zick & Homsy (1982) / Sangani & Acrivos (1982), for the default quadratic and the
//! linear IB forcing (the full tier adds the fractions 0.027, 0.064 and 0.343). The free
//! spheres of [`crate::setups::free_settling`] are tests until free resolved spheres are
//! scenes (issue 19). The isolated sphere at Re_p = 1-100 against an independent FEM
//! solution ([`ISOLATED_FULL`]) is a set-up of the tests and of issue 26's study, not a row:
//! at 8 cells per diameter it costs 11-33 min a Reynolds number (the isolated sphere at
//! Re_p = 54 in the seed's box is wake-drag's full-tier row). Resolution `x/d=<1/N>`: N
//! nominal cells per diameter; the bar is 3 % at every resolution. The array and
//! isolated-sphere cases are scenes (`array.toml`, `isolated.toml` in the benchmark's
//! folder) built and stepped through the scene driver ([`crate::setups::resolved_scene`]). Set-up, references, bars, cost and the measurements:
//! `validation/benchmarks/ib_drag_verification/README.md`.

use crate::setups::resolved_scene::{self, Lateral, SteadyStop};
use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::coupling::resolved::{ForcingScheme, ParticleCoverage, MIN_CELLS_PER_DIAMETER};
use proppant::scene::schema::Coupling;
use proppant::{Error, Result};
use std::f64::consts::PI;

const ARRAY_CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../reference-data/zick_homsy_1982_simple_cubic_K.csv"
));
const ISOLATED_CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../reference-data/isolated_sphere_cd_computed.csv"
));

/// The benchmark's folder: its scene files `array.toml` and `isolated.toml`.
const FOLDER: &str = "ib_drag_verification";

/// Gate (per cent) of the array K at every resolution (issue 7's 3 % at 10 cells per
/// diameter, applied at 8, 10 and 12 by issue 17).
const TOLERANCE_ARRAY: f64 = 3.0;
/// The full tier's array fractions: Zick & Homsy's from c = 0.027 (c = 0.001 and 0.01 are
/// boxes of 8.1 d and 3.7 d a side, whose Stokes steady state alone would take the tier's
/// budget at 10-12 cells per diameter: README, Cost).
const FULL_FRACTIONS: [f64; 5] = [0.027, 0.064, 0.125, 0.216, 0.343];

pub struct IbDragVerification;

/// (solid fraction, K reference, source) rows of the array table.
pub fn array_references() -> Vec<(f64, f64, &'static str)> {
    let mut out = Vec::new();
    for line in ARRAY_CSV.lines() {
        if line.starts_with('#') || line.starts_with("solid_fraction") || line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let c: f64 = f[0].parse().unwrap_or(f64::NAN);
        match f[1].trim().parse::<f64>() {
            Ok(k) => out.push((c, k, "Zick & Homsy 1982 Table 2")),
            Err(_) => out.push((
                c,
                f[2].trim().parse().unwrap_or(f64::NAN),
                "Sangani & Acrivos 1982 series",
            )),
        }
    }
    out
}

/// (Re, Cd_FEM) rows of the isolated-sphere table.
pub fn isolated_references() -> Vec<(f64, f64)> {
    ISOLATED_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("Re") && !l.trim().is_empty())
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((f[0].parse().ok()?, f[1].parse().ok()?))
        })
        .collect()
}

/// Cells per diameter of a resolution label `x/d=<ratio>`.
fn cells_per_diameter(res: &Resolution) -> f64 {
    1.0 / res.size
}

/// Result of one periodic-array run.
#[derive(Debug, Clone, Copy)]
pub struct ArrayRun {
    pub k: f64,
    /// K from the driving pressure gradient, -rho G L^3 / (6 pi mu a U) (momentum balance).
    pub k_from_gradient: f64,
    pub cells_per_diameter: f64,
    pub cells_per_side: usize,
    pub steps: usize,
    pub converged: bool,
    /// Largest |u| over the faces inside the sphere after the last step, over the bulk
    /// velocity (the rigid-motion slip left by the projection).
    pub interior_slip: f64,
    /// Superficial velocity of the velocity field at the end of the last step (after the
    /// imposition and the projection) over the target the forcing holds.
    pub bulk_end_ratio: f64,
}

/// Stokes flow through a simple-cubic array of solid fraction `c` at about
/// `nominal_cells` cells per diameter.
pub fn run_array(c: f64, nominal_cells: f64, max_steps: usize) -> Result<ArrayRun> {
    run_array_at(
        c,
        nominal_cells,
        max_steps,
        [0.0; 3],
        1.0,
        ForcingScheme::default(),
    )
}

/// As [`run_array`] with the sphere centre shifted from the box centre by `shift_cells`
/// (in cells) and the step scaled by `dt_factor` (1: the benchmark's 0.95 of the stable
/// step) and the given forcing, for the sub-cell position, time-step and forcing studies
/// (`validation/tests/resolved_ib_study.rs`).
pub fn run_array_at(
    c: f64,
    nominal_cells: f64,
    max_steps: usize,
    shift_cells: [f64; 3],
    dt_factor: f64,
    forcing: ForcingScheme,
) -> Result<ArrayRun> {
    if !(dt_factor > 0.0 && dt_factor <= 1.0) {
        return Err(Error::invalid("dt_factor", dt_factor, "(0, 1]"));
    }
    let diameter = 1.0e-3;
    let box_side = diameter * (PI / (6.0 * c)).cbrt();
    // whole cells per side, nearest to the nominal resolution but never below the IB's
    // minimum (c = 0.027 at 8 nominal: 21 cells = 7.83 per diameter, so 22)
    let sides = box_side / diameter;
    let n = (nominal_cells * sides)
        .round()
        .max((MIN_CELLS_PER_DIAMETER * sides - 1e-9).ceil())
        .max(1.0) as usize;
    let h = box_side / n as f64;
    let cells = diameter / h;
    if cells < MIN_CELLS_PER_DIAMETER {
        return Err(Error::invalid("cells per diameter", cells, ">= 8"));
    }
    // The scene file's fluid: Re = rho U d / mu = 1e-6 (Stokes flow), U held by
    // mean-velocity forcing along x; the benchmark varies the box, cell size, forcing and step.
    let (mut scene, path) = resolved_scene::load(FOLDER, "array.toml")?;
    let (density, viscosity, bulk_velocity) = match &scene.fluid {
        Some(f) => (
            f.density,
            f.viscosity,
            f.mean_velocity.map_or(f64::NAN, |u| u[0]),
        ),
        None => return Err(Error::invalid("array.toml: [fluid]", "missing", "present")),
    };
    scene.domain.size = [box_side; 3];
    if let Some(f) = scene.fluid.as_mut() {
        f.cell_size = h;
    }
    let centre: [f64; 3] = std::array::from_fn(|d| 0.5 * box_side + shift_cells[d] * h);
    scene.particles[0].diameter = Some(diameter);
    scene.particles[0].positions = vec![centre];
    if let Coupling::Resolved { forcing: f, .. } = &mut scene.coupling {
        *f = forcing;
    }
    // 0.95 of the explicit viscous bound h^2 / (16 nu) (the step is viscous-limited at
    // Re = 1e-6) or of the CFL-0.5 bound at U, whichever is smaller; the viscous term is
    // then explicit (an implicit solve would let the fictitious interior fluid exchange
    // momentum with the outside within a step: measured 10 % low K at nu dt/h^2 = 0.2).
    let nu = viscosity / density;
    let dt = 0.95
        * (0.5 * h / bulk_velocity).min(proppant::fluid::EXPLICIT_VISCOUS_LIMIT * h * h / nu)
        * dt_factor;
    resolved_scene::set_cfd_step(&mut scene, dt)?;
    scene.time.end = max_steps as f64 * dt;
    let mut sim = resolved_scene::build_varied(&scene, &path)?;
    let result = resolved_scene::run_to_steady(
        &mut sim,
        SteadyStop {
            window: 50,
            tolerance: 2e-5,
            min_steps: 200,
            max_steps,
        },
    )?;
    let fluid = sim
        .fluid()
        .ok_or_else(|| Error::Fault("the array scene has no fluid".into()))?;
    let ib = sim
        .ib()
        .ok_or_else(|| Error::Fault("the array scene has no resolved coupling".into()))?;
    let position = [centre];
    let radius = [0.5 * diameter];
    let stokes = 6.0 * PI * viscosity * 0.5 * diameter * bulk_velocity;
    let mut coverage = ParticleCoverage::default();
    coverage.compute_faces(&ib.layouts, position[0], radius[0]);
    let mut interior_slip: f64 = 0.0;
    for (axis, faces) in coverage.faces.iter().enumerate() {
        for p in faces
            .points
            .iter()
            .filter(|p| p.offset.iter().map(|o| o * o).sum::<f64>() < radius[0] * radius[0])
        {
            interior_slip = interior_slip.max(fluid.velocity()[axis].data()[p.index].abs());
        }
    }
    let free = &fluid.face_masks().free()[0];
    let (sum, count) = fluid.velocity()[0]
        .data()
        .iter()
        .zip(free.iter())
        .filter(|(_, &f)| f)
        .fold((0.0, 0usize), |(s, c), (u, _)| (s + u, c + 1));
    let bulk_end = sum / count.max(1) as f64;
    Ok(ArrayRun {
        bulk_end_ratio: bulk_end / bulk_velocity,
        interior_slip: interior_slip / bulk_velocity,
        k: result.forces[0][0] / stokes,
        k_from_gradient: density * fluid.forcing_acceleration() * box_side.powi(3) / stokes,
        cells_per_diameter: cells,
        cells_per_side: n,
        steps: result.steps,
        converged: result.converged,
    })
}

/// Box and run length of an isolated-sphere run (lengths in diameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsolatedSetup {
    pub reynolds: f64,
    pub cells_per_diameter: f64,
    /// Cross-section side (blockage (pi/4)/width^2).
    pub width: f64,
    /// Inlet to sphere centre.
    pub upstream: f64,
    /// Sphere centre to outlet.
    pub downstream: f64,
    pub lateral: Lateral,
    /// Run length in flow-through times of the box, `(upstream + downstream) d / U`.
    pub flow_throughs: f64,
    /// Steady when the drag changed by less than this fraction over `window` steps
    /// (after a third of the run).
    pub tolerance: f64,
    pub window: usize,
    /// The IB forcing (the benchmark: the default, [`ForcingScheme::QuadraticInterpolated`]).
    pub forcing: ForcingScheme,
}

/// The full-tier box: width 10 d (blockage (pi/4)/100 = 0.8 %), inlet 5 d upstream,
/// outlet 15 d downstream, periodic sides (measured at Re = 54, 8 cells per diameter:
/// the same drag as slip walls to 1e-11 over 34 steps, in a third of the wall time),
/// 3 flow-throughs at most, steady after one.
pub const ISOLATED_FULL: IsolatedSetup = IsolatedSetup {
    reynolds: 54.0,
    cells_per_diameter: 8.0,
    width: 10.0,
    upstream: 5.0,
    downstream: 15.0,
    lateral: Lateral::Periodic,
    flow_throughs: 3.0,
    tolerance: 1e-4,
    window: 50,
    forcing: ForcingScheme::QuadraticInterpolated,
};

/// Result of one isolated-sphere run.
#[derive(Debug, Clone, Copy)]
pub struct IsolatedRun {
    pub cd: f64,
    pub steps: usize,
    pub converged: bool,
    /// Relative drag change over the last window.
    pub last_change: f64,
    pub cells: usize,
    pub dt: f64,
}

/// Drag coefficient of an isolated fixed sphere in a uniform stream; `log(step, time,
/// cd)` is called every `window` steps.
pub fn run_isolated_with(
    setup: IsolatedSetup,
    log: &mut dyn FnMut(usize, f64, f64),
) -> Result<IsolatedRun> {
    let (mut scene, path) = resolved_scene::load(FOLDER, "isolated.toml")?;
    let (density, viscosity) = match &scene.fluid {
        Some(f) => (f.density, f.viscosity),
        None => {
            return Err(Error::invalid(
                "isolated.toml: [fluid]",
                "missing",
                "present",
            ))
        }
    };
    let diameter = scene.particles[0].diameter.unwrap_or(f64::NAN);
    let cells = setup.cells_per_diameter;
    let h = diameter / cells;
    let width_cells = (setup.width * cells).round() as usize;
    let length_cells = ((setup.upstream + setup.downstream) * cells).round() as usize;
    // Re_p = rho U d / mu.
    let speed = setup.reynolds * viscosity / (density * diameter);
    let extent = [
        length_cells as f64 * h,
        width_cells as f64 * h,
        width_cells as f64 * h,
    ];
    scene.domain.size = extent;
    resolved_scene::uniform_stream(&mut scene, h, speed, setup.lateral);
    scene.particles[0].positions =
        vec![[setup.upstream * diameter, 0.5 * extent[1], 0.5 * extent[2]]];
    if let Coupling::Resolved { forcing, .. } = &mut scene.coupling {
        *forcing = setup.forcing;
    }
    // Nominal step: 0.225 h / U (half the CFL-0.5 bound at the inflow speed: the flow
    // speeds up around the sphere) or 0.95 of the explicit viscous bound, whichever is
    // smaller; each step is capped at 0.95 of the solver's CFL bound at the current
    // velocity (measured: at Re = 100 the fixed 0.225 h / U broke the CFL bound within
    // 50 steps). The driver has no flow-adaptive resolved step yet (issue 26), so the
    // cap is set on the DEM step (the CFD step is interval x dem_dt) between steps.
    let nu = viscosity / density;
    let dt = (0.225 * h / speed).min(0.95 * proppant::fluid::EXPLICIT_VISCOUS_LIMIT * h * h / nu);
    let duration = setup.flow_throughs * extent[0] / speed;
    resolved_scene::set_cfd_step(&mut scene, dt)?;
    scene.time.end = duration;
    let mut sim = resolved_scene::build_varied(&scene, &path)?;
    let dynamic = 0.5 * density * speed * speed * PI / 4.0 * diameter * diameter;
    let window = setup.window.max(1);
    let mut previous: Option<[f64; 3]> = None;
    let mut last_change = f64::INFINITY;
    let mut steps = 0;
    let mut time = 0.0;
    let mut converged = false;
    while time < duration {
        let cfl_bound = sim
            .fluid()
            .map_or(f64::NAN, |f| f.stable_dt(f.numerics().cfl));
        let step_dt = dt.min(0.95 * cfl_bound);
        if let Some(dem) = sim.dem_mut() {
            dem.set_time_step(proppant::dem::TimeStep::Fixed(step_dt))?;
        }
        sim.step()?;
        steps += 1;
        time += step_dt;
        if steps % window != 0 {
            continue;
        }
        // As run_to_steady: the largest component change over the force magnitude.
        let f = resolved_scene::forces(&sim)?[0];
        log(steps, time, f[0] / dynamic);
        if let Some(p) = previous {
            last_change = resolved_scene::relative_change(&[f], &[p]);
        }
        previous = Some(f);
        if time >= duration / 3.0 && last_change < setup.tolerance {
            converged = true;
            break;
        }
    }
    let cd = resolved_scene::forces(&sim)?[0][0] / dynamic;
    let cells_total = sim.fluid().map_or(0, |f| f.grid().cells());
    Ok(IsolatedRun {
        cd,
        steps,
        converged,
        last_change,
        cells: cells_total,
        dt,
    })
}

impl Benchmark for IbDragVerification {
    fn name(&self) -> &'static str {
        "ib-drag-verification"
    }
    fn seed_section(&self) -> &'static str {
        "3.1.4 (eqs 3.24-3.34), verification of the resolved coupling"
    }
    fn description(&self) -> &'static str {
        "Fixed resolved spheres: Stokes drag K = F/(6 pi mu a U) of a simple-cubic periodic array \
         (U superficial, driven by a bulk-velocity-holding pressure gradient, marched to steady \
         state) against Zick & Homsy (1982) / Sangani & Acrivos (1982), c = 0.125 and 0.216 \
         (quick) and 0.027-0.343 (full). Forcing: interpolated direct forcing on the \
         MAC faces (default: quadratic profile on every first-layer face; array rows marked \
         `linear`: the linear profile on the covered first-layer faces), force by momentum exchange."
    }
    fn references(&self) -> Vec<Reference> {
        vec![Reference::new(
            "Zick & Homsy (1982) Table 2; Sangani & Acrivos (1982) series",
            "reference-data/zick_homsy_1982_simple_cubic_K.csv (printed, via the Basilisk test \
                 src/test/spheres.c; series computed from coefficients quoted in public code)",
        )]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        let cells: &[f64] = match tier {
            Tier::Quick => &[8.0, 10.0, 12.0],
            Tier::Full => &[8.0, 10.0, 12.0],
        };
        cells
            .iter()
            .map(|&n| Resolution::new(format!("x/d={}", trim(1.0 / n)), 1.0 / n))
            .collect()
    }
    fn run(&self, tier: Tier, res: &Resolution, progress: &dyn Progress) -> Result<RunOutput> {
        let n = cells_per_diameter(res);
        let mut out = RunOutput::default();
        let fractions: &[f64] = match tier {
            Tier::Quick => &[0.125, 0.216],
            Tier::Full => &FULL_FRACTIONS,
        };
        let references = array_references();
        for (k, (forcing, suffix, c)) in super::ib_forcing_cases(fractions).enumerate() {
            let case = format!("array c={c}{suffix}");
            progress.update(&case, k as f64 / (2 * fractions.len()) as f64);
            let Some(&(_, k_ref, source)) = references.iter().find(|r| (r.0 - c).abs() < 1e-12)
            else {
                continue;
            };
            let start = std::time::Instant::now();
            let run = run_array_at(c, n, 40_000, [0.0; 3], 1.0, forcing)?;
            let wall = start.elapsed().as_secs_f64();
            let tolerance = TOLERANCE_ARRAY;
            out.measurements
                .push(Measurement::relative(&case, "K", run.k, k_ref, tolerance).with_wall_s(wall));
            out.notes.push(format!(
                "{case} {}: {} cells per side, realised d/h = {:.2}, {} steps ({}), K = {:.4} \
                 (from the driving gradient {:.4}) vs {k_ref} ({source})",
                res.label,
                run.cells_per_side,
                run.cells_per_diameter,
                run.steps,
                if run.converged {
                    "steady"
                } else {
                    "NOT converged"
                },
                run.k,
                run.k_from_gradient
            ));
        }
        if tier == Tier::Quick {
            out.notes.push(
                "The free spheres (settling in the array; settling from rest, issue 7) are not \
                 rows of either tier until free resolved spheres are scenes (issue 19): their \
                 set-ups (crate::setups::free_settling) step the solvers outside the scene \
                 driver, and the settling box is ~1.2 million cells x ~2000 steps at 8 cells per \
                 diameter. They run as tests (validation/tests/resolved_free_settling.rs)."
                    .to_string(),
            );
            out.notes.push(
                "The isolated sphere is not a row of either tier: measured at 8 cells per diameter \
                 in the 0.8 %-blockage box (1.02e6 cells, 0.5 s per step on 2 cores) it is steady \
                 after 750 steps at Re_p = 54 and 100 and 2200 at Re_p = 10, i.e. 11-33 min per \
                 Reynolds number, more than the full tier's budget allows beside the rest; its \
                 Re_p = 54 drag is wake-drag's isolated row (in the seed's 12.5 d box in the full \
                 tier)."
                    .to_string(),
            );
        }
        Ok(out)
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "ib-array-K",
            "Stokes drag of a simple-cubic array: K against solid fraction",
            "solid fraction c",
            "K = F / (6 pi mu a U)",
        );
        let mut reference: Vec<(f64, f64)> =
            array_references().iter().map(|r| (r.0, r.1)).collect();
        reference.sort_by(|a, b| a.0.total_cmp(&b.0));
        fig.series.push(Series::new(
            "Zick & Homsy / Sangani & Acrivos",
            reference,
            SeriesStyle::Dashed,
        ));
        let mut labels: Vec<&str> = rows.iter().map(|r| r.resolution.as_str()).collect();
        labels.sort();
        labels.dedup();
        // Case `array c=<c>[ linear]`: one series per forcing and resolution.
        let fraction = |case: &str| -> Option<f64> {
            case.strip_prefix("array c=")?
                .split_whitespace()
                .next()?
                .parse()
                .ok()
        };
        for (label, suffix) in labels.iter().flat_map(|l| [(*l, ""), (*l, " linear")]) {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| {
                    r.resolution == label
                        && r.metric == "K"
                        && r.case.ends_with(" linear") != suffix.is_empty()
                })
                .filter_map(|r| Some((fraction(&r.case)?, r.value)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !pts.is_empty() {
                fig.series.push(Series::new(
                    format!("IB{suffix} {label}"),
                    pts,
                    SeriesStyle::LineMarkers,
                ));
            }
        }
        vec![fig]
    }
}

/// A short decimal for labels (0.125, 0.1, 0.0833).
fn trim(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
