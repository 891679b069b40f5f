//! `sludge-line` (seed section 4.2.2.3, Fig 4.4): 0.5 mm particles (2600 kg/m^3, Table 4.1)
//! placed at random without overlap at C = 10-50 % in a box periodic in x and y with
//! no-slip fluid walls at top and bottom, no DEM walls, particles destroyed at the bottom;
//! the settling rate of the uppermost ~0.5 % of the particles against Richardson-Zaki
//! (eq 2.1, exponent for the single-particle Re_p).
//!
//! Set-up, references, bars and cost: `validation/benchmarks/sludge_line/README.md`.

use crate::setups::unresolved_scene as scene;
use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::scene::schema::{AutoKeyword, Coupling, CouplingModel, Placement, TimeStep};
use proppant::scene::Scene;
use proppant::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The benchmark's scene (the quick tier's case), read as `proppant run` reads it.
pub const SCENE: &str = include_str!("scene.toml");
/// Its path from the repository root (named in errors, and what `proppant check` accepts).
pub const SCENE_FILE: &str = "validation/benchmarks/sludge_line/scene.toml";
/// Particle diameter of the scene [m] (Table 4.1).
pub const PARTICLE_DIAMETER: f64 = 500e-6;
/// Concentrations of Fig 4.4.
pub const CONCENTRATIONS: [f64; 5] = [0.10, 0.20, 0.30, 0.40, 0.50];
/// The full tier's concentrations: C = 40 % and 50 % are left out for cost (the seed's
/// box at the DEM step of 2e-6 s: ~1000 s and ~3000 s per model, against ~520 s for
/// C = 10-30 % together; README, Cost).
pub const FULL_CONCENTRATIONS: [f64; 3] = [0.10, 0.20, 0.30];
/// Bars on the mean error over the concentrations [%].
const MODEL_A_MEAN_BAR_PCT: f64 = 8.0;
const MODEL_B_MEAN_BAR_PCT: f64 = 10.0;
/// Bar of steady hindered settling: the rate over the second half of the measuring window
/// within 3 % of the rate over its first half (issue 17).
const STEADY_TOLERANCE_PCT: f64 = 3.0;
/// The sludge line is the mean height of the uppermost 0.5 % of particles, at least this many.
const MIN_TOP_COUNT: usize = 10;
/// Random sequential addition is used up to this concentration, a randomly vacated and
/// jittered fcc lattice above (RSA jams near 38 %).
const RSA_LIMIT: f64 = 0.35;

/// The box and time integration of one tier.
#[derive(Debug, Clone, Copy)]
pub struct SludgeControls {
    /// Cells across x and y, and along z, at x_cfd = 3.33 d.
    pub cells: [usize; 3],
    /// DEM step: None = the scene's (2e-6 s), `Some(TimeStep::Auto(..))` = the time-step
    /// guard's (`dem_dt = "auto"`, re-fixed before each CFD step).
    pub dem_dt: Option<TimeStep>,
    pub dem_steps_per_cfd_step: usize,
    /// The run lasts at least this long [s] ...
    pub min_end_time: f64,
    /// ... and at least this many fluid-cell heights of sludge-line travel at the
    /// Richardson-Zaki rate (the rate is measured only after the line has left its top
    /// cell, see [`settle`]).
    pub cell_crossings: f64,
}

impl SludgeControls {
    /// The seed's 8 x 8 x 24 mm (5 x 5 x 14 cells of 3.33 d = 8.3 x 8.3 x 23.3 mm), the
    /// time-step guard's DEM step (`"auto"`; the scene's fixed 2e-6 s was refused there at
    /// C = 10 %, a grain at 0.25 m/s: limit 1.80e-6 s) x 10, about the seed's CFD step of
    /// 2e-5 s, C = 10-30 % ([`FULL_CONCENTRATIONS`]).
    pub fn full() -> Self {
        Self {
            cells: [5, 5, 14],
            dem_dt: Some(TimeStep::Auto(AutoKeyword::Auto)),
            dem_steps_per_cfd_step: 10,
            min_end_time: 0.3,
            cell_crossings: 3.0,
        }
    }
    /// Quick (the scene file's): 3 x 3 x 5 cells (5 x 5 x 8.3 mm), the DEM step of the
    /// time-step guard, 10 DEM steps per CFD step (about the seed's 2e-5 s; the explicit drag
    /// exchange at C = 50 % diverges with 1e-4 s), C = 10 % only, for 2.5 cell heights of
    /// travel (~0.15 s): one to leave the top cell, 1.5 measured. Denser suspensions settle
    /// slower and hold more particles: C = 30 % would need ~0.45 s and ~3x the particles.
    pub fn quick() -> Self {
        Self {
            cells: [3, 3, 5],
            dem_dt: None,
            dem_steps_per_cfd_step: 10,
            min_end_time: 0.05,
            cell_crossings: 2.5,
        }
    }

    /// End time of the run at concentration `c` [s].
    pub fn end_time(&self, c: f64) -> Result<f64> {
        let h = 3.33 * PARTICLE_DIAMETER;
        Ok(self
            .min_end_time
            .max(self.cell_crossings * h / richardson_zaki_rate(c)?))
    }
}

/// Particle centres at solid fraction `c` in the periodic-x/y box `extent`, no overlap.
pub fn place(c: f64, extent: [f64; 3], d: f64, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let volume = extent[0] * extent[1] * extent[2];
    let count = (c * volume / (std::f64::consts::PI * d * d * d / 6.0)).round() as usize;
    let r = 0.5 * d;
    let zlo = r;
    let zhi = extent[2] - r;
    if c <= RSA_LIMIT {
        // random sequential addition with a cell list (cells of edge >= d)
        let nc = [
            (extent[0] / d).floor().max(1.0) as usize,
            (extent[1] / d).floor().max(1.0) as usize,
            (extent[2] / d).floor().max(1.0) as usize,
        ];
        let mut bins: Vec<Vec<usize>> = vec![Vec::new(); nc[0] * nc[1] * nc[2]];
        let bin = |x: [f64; 3]| -> [usize; 3] {
            std::array::from_fn(|a| ((x[a] / extent[a] * nc[a] as f64) as usize).min(nc[a] - 1))
        };
        let mut out: Vec<[f64; 3]> = Vec::with_capacity(count);
        let mut attempts = 0usize;
        while out.len() < count && attempts < 1000 * count.max(1) {
            attempts += 1;
            let x = [
                rng.gen::<f64>() * extent[0],
                rng.gen::<f64>() * extent[1],
                zlo + rng.gen::<f64>() * (zhi - zlo),
            ];
            let b = bin(x);
            let mut ok = true;
            'search: for dk in -1i64..=1 {
                let k = b[2] as i64 + dk;
                if k < 0 || k >= nc[2] as i64 {
                    continue;
                }
                for dj in -1i64..=1 {
                    for di in -1i64..=1 {
                        let i = (b[0] as i64 + di).rem_euclid(nc[0] as i64) as usize;
                        let j = (b[1] as i64 + dj).rem_euclid(nc[1] as i64) as usize;
                        for &q in &bins[i + nc[0] * (j + nc[1] * k as usize)] {
                            let y = out[q];
                            let mut s = 0.0;
                            for a in 0..3 {
                                let mut dx = x[a] - y[a];
                                if a < 2 {
                                    dx -= extent[a] * (dx / extent[a]).round();
                                }
                                s += dx * dx;
                            }
                            if s < d * d {
                                ok = false;
                                break 'search;
                            }
                        }
                    }
                }
            }
            if ok {
                bins[b[0] + nc[0] * (b[1] + nc[1] * b[2])].push(out.len());
                out.push(x);
            }
        }
        out
    } else {
        // fcc sites (4 per cubic cell of edge a), as many cells as fit; keep a random subset
        let a_target = (4.0 * std::f64::consts::PI * d * d * d / 6.0 / c).cbrt();
        // whole fcc cells across the periodic axes (spacing <= target: more sites than needed)
        let m = [
            (extent[0] / a_target).ceil().max(1.0) as usize,
            (extent[1] / a_target).ceil().max(1.0) as usize,
            ((zhi - zlo) / a_target).floor() as usize + 1,
        ];
        let a = [
            extent[0] / m[0] as f64,
            extent[1] / m[1] as f64,
            ((zhi - zlo) / (m[2] as f64 - 0.5).max(1.0)).min(a_target),
        ];
        let basis = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.5, 0.0, 0.5],
            [0.0, 0.5, 0.5],
        ];
        let mut sites = Vec::new();
        for k in 0..m[2] {
            for j in 0..m[1] {
                for i in 0..m[0] {
                    for b in &basis {
                        let z = zlo + (k as f64 + b[2]) * a[2];
                        if z > zhi {
                            continue;
                        }
                        sites.push([(i as f64 + b[0]) * a[0], (j as f64 + b[1]) * a[1], z]);
                    }
                }
            }
        }
        // nearest-neighbour distance a/sqrt(2): jitter each axis by up to a quarter of the gap
        let amin = a.iter().copied().fold(f64::INFINITY, f64::min);
        let nearest = amin / 2f64.sqrt();
        let jitter = (0.25 * (nearest - d)).max(0.0) / 3f64.sqrt();
        debug_assert!(nearest >= d, "fcc spacing {nearest} below the diameter {d}");
        // random subset (partial Fisher-Yates)
        let keep = count.min(sites.len());
        for s in 0..keep {
            let t = rng.gen_range(s..sites.len());
            sites.swap(s, t);
        }
        sites.truncate(keep);
        for x in &mut sites {
            for (axis, v) in x.iter_mut().enumerate() {
                *v += jitter * (2.0 * rng.gen::<f64>() - 1.0);
                if axis < 2 {
                    *v = v.rem_euclid(extent[axis]);
                } else {
                    *v = v.clamp(zlo, zhi);
                }
            }
        }
        sites
    }
}

/// What one settling run produced.
#[derive(Debug, Clone)]
pub struct SludgeRun {
    pub concentration_placed: f64,
    /// (time, mean height of the uppermost particles) per CFD step.
    pub sludge_line: Vec<(f64, f64)>,
    /// Particles at the start, and how many of the uppermost form the sludge line.
    pub count: usize,
    pub top_count: usize,
    /// Settling rate of the sludge line from the time it has left its top fluid cell to
    /// the end [m/s] (NaN when it never left it).
    pub settling_rate: f64,
    /// The same rate over the first and the second half of that window [m/s] (steady
    /// hindered settling: the two agree).
    pub rate_first_half: f64,
    pub rate_second_half: f64,
    /// Start of the measuring window [s].
    pub window_start: f64,
    /// Particles x DEM steps of the run, and its wall time [s] (fluid solve included).
    pub particle_steps: f64,
    pub wall_s: f64,
}

/// The benchmark's scene at concentration `c` with `model` and the box and steps of
/// `controls`; it runs for [`SludgeControls::end_time`].
pub fn sludge_scene(c: f64, model: CouplingModel, controls: SludgeControls) -> Result<Scene> {
    let mut s = scene::parse(SCENE, SCENE_FILE)?;
    let h = 3.33 * PARTICLE_DIAMETER;
    s.domain.size = controls.cells.map(|n| n as f64 * h);
    if let Some(fluid) = s.fluid.as_mut() {
        fluid.cell_size = h;
    }
    if let Some(dt) = controls.dem_dt {
        s.time.dem_dt = dt;
    }
    s.time.end = controls.end_time(c)?;
    if let Coupling::Unresolved {
        model: m, interval, ..
    } = scene::unresolved_section(&mut s)?
    {
        *m = model;
        *interval = controls.dem_steps_per_cfd_step;
    }
    let extent = s.domain.size;
    let group = s.particles.first_mut().ok_or_else(|| {
        proppant::Error::Fault("the sludge-line scene has no particle group".into())
    })?;
    // the benchmark's own periodic placement, given to the scene as explicit positions
    group.placement = Placement::Explicit;
    group.volume_fraction = None;
    group.positions = place(c, extent, PARTICLE_DIAMETER, 1954 + (100.0 * c) as u64);
    Ok(s)
}

/// Settle the suspension at concentration `c` with `model`. The sludge line is the mean
/// height of the uppermost 0.5 % of the particles (at least 10), as the seed measures it.
/// Its rate is the least-squares slope from the moment the line is one fluid cell below
/// its start to the end: while the line is still inside the top cell that cell empties,
/// its void fraction rises above the suspension's and the uppermost particles settle up
/// to ~25 % faster than the suspension (the start-up transient of an unresolved front).
pub fn settle(
    c: f64,
    model: CouplingModel,
    controls: SludgeControls,
    progress: &dyn Progress,
    case: &str,
) -> Result<SludgeRun> {
    let started = std::time::Instant::now();
    let s = sludge_scene(c, model, controls)?;
    let end_time = s.time.end;
    let mut sim = scene::build(&s, SCENE_FILE)?;
    let h = scene::fluid(&sim)?.grid().h;
    let count = scene::dem(&sim)?.particles().len();
    let extent = s.domain.size;
    let d = PARTICLE_DIAMETER;
    let placed =
        count as f64 * std::f64::consts::PI * d * d * d / 6.0 / (extent[0] * extent[1] * extent[2]);
    let top_count = ((0.005 * count as f64).round() as usize).max(MIN_TOP_COUNT);
    let mut line = Vec::new();
    let mut heights: Vec<f64> = Vec::with_capacity(count);
    let mut particle_steps = 0.0;
    while scene::running(&sim) {
        particle_steps +=
            (scene::dem(&sim)?.particles().len() * controls.dem_steps_per_cfd_step) as f64;
        sim.step()?;
        heights.clear();
        heights.extend(scene::dem(&sim)?.particles().position.iter().map(|x| x[2]));
        if heights.len() < top_count {
            break;
        }
        let k = heights.len() - top_count;
        heights.select_nth_unstable_by(k, |a, b| a.total_cmp(b));
        let mean = heights[k..].iter().sum::<f64>() / top_count as f64;
        line.push((sim.time(), mean));
        progress.update(case, sim.time() / end_time);
    }
    let start_height = line.first().map(|p| p.1).unwrap_or(f64::NAN);
    let first = line
        .iter()
        .position(|p| p.1 <= start_height - h)
        .unwrap_or(line.len());
    let tail = &line[first..];
    let (first_half, second_half) = tail.split_at(tail.len() / 2);
    Ok(SludgeRun {
        concentration_placed: placed,
        top_count,
        count,
        window_start: tail.first().map(|p| p.0).unwrap_or(f64::NAN),
        settling_rate: settling_rate(tail),
        rate_first_half: settling_rate(first_half),
        rate_second_half: settling_rate(second_half),
        sludge_line: line,
        particle_steps,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Downward rate of a (time, height) series: minus its least-squares slope [m/s]; NaN with
/// fewer than [`MIN_WINDOW_SAMPLES`] samples.
fn settling_rate(points: &[(f64, f64)]) -> f64 {
    if points.len() < MIN_WINDOW_SAMPLES {
        return f64::NAN;
    }
    let n = points.len() as f64;
    let (mt, mz) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, z)| (a + t / n, b + z / n));
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (t, z) in points {
        sxy += (t - mt) * (z - mz);
        sxx += (t - mt) * (t - mt);
    }
    -sxy / sxx
}

/// The bar of a model's rates [%] (issue 6).
fn mean_bar(model: CouplingModel) -> f64 {
    match model {
        CouplingModel::A => MODEL_A_MEAN_BAR_PCT,
        CouplingModel::B => MODEL_B_MEAN_BAR_PCT,
    }
}

/// The row label of a coupling model.
fn model_label(model: CouplingModel) -> &'static str {
    match model {
        CouplingModel::A => "model-a",
        CouplingModel::B => "model-b",
    }
}

/// Fewest CFD steps in the measuring window for a rate to be reported.
const MIN_WINDOW_SAMPLES: usize = 20;

/// Single-particle terminal velocity and Reynolds number, eqs 1.1-1.3.
fn single_particle() -> Result<(f64, f64)> {
    let sphere = scene::settling_sphere(&scene::parse(SCENE, SCENE_FILE)?)?;
    let v_t = proppant::correlations::terminal_velocity(
        &sphere,
        proppant::correlations::SingleSphereDrag::DallaValle,
    )?;
    // eq 1.2
    let re = sphere.fluid_density * v_t * sphere.particle_diameter / sphere.fluid_viscosity;
    Ok((v_t, re))
}

/// Richardson-Zaki hindered settling rate at concentration `c`, eq 2.1.
pub fn richardson_zaki_rate(c: f64) -> Result<f64> {
    let (v_t, re) = single_particle()?;
    let n = proppant::correlations::richardson_zaki_exponent(re)?;
    Ok(v_t * (1.0 - c).powf(n))
}

/// `sludge-line`.
pub struct SludgeLine;

impl Benchmark for SludgeLine {
    fn name(&self) -> &'static str {
        "sludge-line"
    }
    fn seed_section(&self) -> &'static str {
        "4.2.2.3, Fig 4.4"
    }
    fn description(&self) -> &'static str {
        "Batch settling of a suspension of 0.5 mm spheres (2600 kg/m^3) under the unresolved \
         coupling (Di Felice, divided void fraction, x_cfd = 3.33 d), Model A and B, at \
         C = 10-30 % (full tier; the seed's Fig 4.4 runs 10-50 %): periodic in x and y, no-slip fluid walls at top and bottom, particles \
         destroyed at the bottom. The settling rate of the uppermost 0.5 % of the particles \
         (at least 10), fitted from the time the line has left its top fluid cell to the end \
         (the run lasts that plus 1.5 (quick) or 2 (full) cell heights at the Richardson-Zaki \
         rate; quick: C = 10 % only, 5 x 5 x 8.3 mm), is compared with Richardson & Zaki's \
         eq 2.1 with n for the single-particle Re_p; the mean error over C is gated."
    }
    fn references(&self) -> Vec<Reference> {
        vec![
            Reference::new(
                "Richardson & Zaki (1954) eq 2.1, n = 4.45 Re^-0.1 (1 < Re < 200), v_t from eqs 1.1-1.3",
                "computed by proppant::correlations (richardson_zaki_exponent, terminal_velocity)",
            ),
            Reference::new(
                "Garside & Al-Dibouni (1977) exponent (context, not gated)",
                "proppant::correlations::garside_al_dibouni_exponent_1977",
            ),
            Reference::new(
                "Richardson & Zaki (1954) measured sedimentation exponents (context)",
                "reference-data/rz1954_tableI_II_sedimentation_measured_n.csv (printed)",
            ),
        ]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        let _ = tier;
        vec![Resolution::new("x/d=3.33", 3.33 * PARTICLE_DIAMETER)]
    }
    fn run(
        &self,
        tier: Tier,
        _resolution: &Resolution,
        progress: &dyn Progress,
    ) -> Result<RunOutput> {
        let controls = match tier {
            Tier::Quick => SludgeControls::quick(),
            Tier::Full => SludgeControls::full(),
        };
        let mut out = RunOutput::default();
        let mut fig = Figure::new(
            "sludge-line-height",
            "Height of the uppermost particles",
            "time [s]",
            "height [m]",
        );
        let concentrations: &[f64] = match tier {
            Tier::Quick => &[0.10],
            Tier::Full => &FULL_CONCENTRATIONS,
        };
        let label_c = |c: f64| format!("{}", (100.0 * c).round());
        let span = match concentrations {
            [one] => label_c(*one),
            [first, .., last] => format!("{}-{}", label_c(*first), label_c(*last)),
            [] => String::new(),
        };
        for model in [CouplingModel::A, CouplingModel::B] {
            let mut errors = Vec::new();
            let mut wall_total = 0.0;
            let (mut steps_total, mut cost_wall) = (0.0, 0.0);
            for &c in concentrations {
                let case = format!("{}-C={}", model_label(model), label_c(c));
                let run = settle(c, model, controls, progress, &case)?;
                let wall = run.wall_s;
                wall_total += wall;
                steps_total += run.particle_steps;
                cost_wall += wall;
                let reference = richardson_zaki_rate(run.concentration_placed)?;
                let bar = mean_bar(model);
                let m = Measurement::relative(
                    &case,
                    "settling-rate",
                    run.settling_rate,
                    reference,
                    bar,
                )
                .with_wall_s(wall);
                errors.push(m.error_pct);
                out.measurements.push(m);
                // steady hindered settling (issue 17): the rate over the second half of the
                // window against the rate over its first half
                out.measurements.push(
                    Measurement::relative(
                        &case,
                        "settling-rate second half vs first half",
                        run.rate_second_half,
                        run.rate_first_half,
                        STEADY_TOLERANCE_PCT,
                    )
                    .with_wall_s(wall),
                );
                fig = fig.with_series(Series::new(
                    case.clone(),
                    run.sludge_line.clone(),
                    SeriesStyle::Line,
                ));
                let end = run.sludge_line.last().map(|p| p.0).unwrap_or(0.0);
                out.notes.push(format!(
                    "{case}: placed C = {:.3} ({} particles; the sludge line is the mean height of the \
                     uppermost {}, {:.1} %), sludge-line rate {:.4e} m/s (fitted over {:.3}-{:.3} s, after \
                     the line left its top cell; first / second half of that window {:.4e} / {:.4e} m/s) \
                     vs Richardson-Zaki {:.4e} m/s",
                    run.concentration_placed,
                    run.count,
                    run.top_count,
                    100.0 * run.top_count as f64 / run.count as f64,
                    run.settling_rate,
                    run.window_start,
                    end,
                    run.rate_first_half,
                    run.rate_second_half,
                    reference
                ));
            }
            let mean = errors.iter().sum::<f64>() / errors.len() as f64;
            let bar = mean_bar(model);
            out.measurements.push(
                Measurement::absolute(
                    format!("{}-mean-C={span}", model_label(model)),
                    "mean-error-pct-abs",
                    mean,
                    0.0,
                    bar,
                )
                .with_wall_s(wall_total),
            );
            // Coupled cost (issue 6): wall time of the whole coupled run (fluid solve, void
            // fraction, forces, DEM sub-steps) per particle and DEM step; no peer publishes it.
            out.measurements.push(
                Measurement::absolute(
                    format!("{}-C={span}", model_label(model)),
                    "cost: coupled-ns-per-particle-step",
                    1e9 * cost_wall / steps_total,
                    0.0,
                    f64::INFINITY,
                )
                .with_wall_s(cost_wall),
            );
        }
        out.notes.push(NOTE.to_string());
        out.figures.push(fig);
        Ok(out)
    }
    /// The seed's mean errors against Richardson-Zaki over C = 10-50 % (section 4.2.2.3, Fig 4.4).
    fn seed_errors(&self) -> Vec<crate::SeedError> {
        let text = "seed 4.2.2.3 (Fig 4.4): errors \"from between 9.4 to 13.7 % with mean value of \
                    11.4 % for Model A [...] 4.5 % to 19.6 % with a mean value of 13.4 % [...] Model B\"";
        vec![
            crate::SeedError::new(
                "model-a-mean",
                "mean-error-pct-abs",
                "Model A, mean over C = 10-50 %",
                11.4,
                text,
            ),
            crate::SeedError::new(
                "model-b-mean",
                "mean-error-pct-abs",
                "Model B, mean over C = 10-50 %",
                13.4,
                text,
            ),
        ]
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "hindered-settling",
            "Sludge-line settling rate / v_t against concentration (cf. seed Fig 4.4)",
            "C",
            "v_c / v_t",
        );
        let Ok((v_t, re)) = single_particle() else {
            return vec![];
        };
        let curve = |n: f64| -> Vec<(f64, f64)> {
            (0..=60)
                .map(|k| k as f64 / 100.0)
                .map(|c| (c, (1.0 - c).powf(n)))
                .collect()
        };
        if let Ok(n) = proppant::correlations::richardson_zaki_exponent(re) {
            fig = fig.with_series(Series::new(
                format!("Richardson-Zaki eq 2.1 (n = {n:.2})"),
                curve(n),
                SeriesStyle::Line,
            ));
        }
        if let Ok(n) = proppant::correlations::garside_al_dibouni_exponent_1977(re) {
            fig = fig.with_series(Series::new(
                format!("Garside & Al-Dibouni 1977 (n = {n:.2})"),
                curve(n),
                SeriesStyle::Dashed,
            ));
        }
        // printed R&Z exponents of the runs closest in Re (Tables I-II)
        let table = include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../reference-data/rz1954_tableI_II_sedimentation_measured_n.csv"
        ));
        let mut measured: Vec<(f64, f64)> = table
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .filter_map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                Some((
                    f.get(9)?.parse::<f64>().ok()?,
                    f.get(14)?.parse::<f64>().ok()?,
                ))
            })
            .collect();
        measured.sort_by(|a, b| {
            (a.0.ln() - re.ln())
                .abs()
                .total_cmp(&(b.0.ln() - re.ln()).abs())
        });
        for (re_m, n) in measured.into_iter().take(2) {
            fig = fig.with_series(Series::new(
                format!("R&Z 1954 measured n = {n} (Re = {re_m})"),
                curve(n),
                SeriesStyle::Dashed,
            ));
        }
        for model in ["model-a", "model-b"] {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.metric == "settling-rate" && r.case.starts_with(model))
                .filter_map(|r| {
                    let c: f64 = r.case.split("C=").nth(1)?.parse().ok()?;
                    Some((c / 100.0, r.value / v_t))
                })
                .collect();
            fig = fig.with_series(Series::new(
                format!("proppant {model}"),
                pts,
                SeriesStyle::Markers,
            ));
        }
        vec![fig]
    }
}

const NOTE: &str = "How the sludge line moves (C = 10 %, Model A, measured during issue 6 in \
    boxes of 5 x 5 x 6.7 mm to 0.05 s and 5 x 5 x 23.3 mm to 0.21 s, before the fluid's \
    conservative momentum update): while the line is inside the top fluid \
    cell it accelerates to ~1.23 x Richardson-Zaki (that cell empties, its alpha_f rises above \
    the suspension's, and the uppermost particles feel less hindrance); once it has left the \
    top cell its speed oscillates by about +-15 % with each cell it crosses (period h / v_s) \
    around a value below Richardson-Zaki. The former quick run (0.05 s in a 6.7 mm box) ended \
    while the line was still in the top cell and read 24-54 % fast; its rate is now fitted only \
    after the line has left the top cell. The fluid-velocity spikes seen in these runs (cell \
    mean u_z up to ~1e-2 m/s for one CFD step) come from the divided scheme's satellite points \
    crossing cell faces: alpha_f jumps by V_p / (29 V_c) = 5e-4 within one step and \
    d(alpha_f)/dt of the continuity equation follows; particles removed at the bottom (whose \
    volume a closed box cannot replace by inflow) are now taken out of d(alpha_f)/dt, which \
    moved the old quick C = 10 % row by 1.5 points only. Where the quick C = 10 % error comes \
    from (measured for issue 6, Model A): not the closure, whose homogeneous limit (Di Felice \
    with Re_p on the superficial slip; Models A and B give the same balance) is 2.7 % faster \
    than Richardson-Zaki at C = 10 % (3.2 / 0.4 / -7.0 / -18.9 % at 20-50 %); particles \
    inside the suspension settle at 1.03-1.09 x Richardson-Zaki. The line itself runs at \
    ~1.05 x until t = 0.09 s and then slows to ~0.7 x while the gap between the topmost \
    particle and the top-10 mean grows from 0.05 h to 0.3 h (the interface spreads); the \
    window includes that phase. The suspension's return flow arrives in one-step pulses: \
    the divided alpha_f moves only when a satellite point crosses a face, so the layer-mean \
    u_z of the bottom cells is 1.0e-2 or 2.3e-2 m/s in 11 % of the CFD steps (782 of 7000; \
    14 of them at a removal) and ~1e-4 m/s between them, while its mean (2.9e-3 m/s in the \
    third layer) is the expected (1 - alpha_f) v / alpha_f = 3.5e-3 m/s; with the particles' \
    response time of ~200 CFD steps and a drag exponent of ~1.4 in the slip this costs only \
    ~1 % of the rate (estimate, not measured). The filtered drag sampling of \
    `VelocitySampling::Smoothed` makes the line 19 % fast (its alpha_f at the line includes \
    the clear fluid above), so it is not used here.";
