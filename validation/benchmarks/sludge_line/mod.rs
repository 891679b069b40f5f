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
use proppant::coupling::unresolved::{
    CoupledSimulation, CouplingModel, CouplingSettings, SuspensionDragLaw, VelocitySampling,
    VoidFractionScheme,
};
use proppant::dem::{Boundary, Domain, ParticleInit};
use proppant::fluid::{Boundaries, FluidSolver};
use proppant::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Particle density of section 4.2.2.3 [kg/m^3].
pub const PARTICLE_DENSITY: f64 = 2600.0;
/// Concentrations of Fig 4.4.
pub const CONCENTRATIONS: [f64; 5] = [0.10, 0.20, 0.30, 0.40, 0.50];
/// Bars on the mean error over the concentrations [%].
const MODEL_A_MEAN_BAR_PCT: f64 = 8.0;
const MODEL_B_MEAN_BAR_PCT: f64 = 10.0;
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
    pub dem_dt: f64,
    pub dem_steps_per_cfd_step: usize,
    /// The run lasts at least this long [s] ...
    pub min_end_time: f64,
    /// ... and at least this many fluid-cell heights of sludge-line travel at the
    /// Richardson-Zaki rate (the rate is measured only after the line has left its top
    /// cell, see [`settle`]).
    pub cell_crossings: f64,
}

impl SludgeControls {
    /// The seed's 8 x 8 x 24 mm (5 x 5 x 14 cells of 3.33 d = 8.3 x 8.3 x 23.3 mm), DEM dt
    /// 2e-7 s x 100, C = 10-50 %.
    pub fn full() -> Self {
        Self {
            cells: [5, 5, 14],
            dem_dt: 2e-7,
            dem_steps_per_cfd_step: 100,
            min_end_time: 0.3,
            cell_crossings: 3.0,
        }
    }
    /// Quick: 3 x 3 x 5 cells (5 x 5 x 8.3 mm), DEM dt 2e-6 s (Hertz guard at 4 % of
    /// T_Hertz), 10 DEM steps per CFD step (the seed's 2e-5 s; the explicit drag exchange
    /// at C = 50 % diverges with 1e-4 s), C = 10 % only, for 2.5 cell heights of travel
    /// (~0.15 s): one to leave the top cell, 1.5 measured. Denser suspensions settle
    /// slower and hold more particles: C = 30 % would need ~0.45 s and ~3x the particles.
    pub fn quick() -> Self {
        Self {
            cells: [3, 3, 5],
            dem_dt: 2e-6,
            dem_steps_per_cfd_step: 10,
            min_end_time: 0.05,
            cell_crossings: 2.5,
        }
    }

    /// End time of the run at concentration `c` [s].
    pub fn end_time(&self, c: f64) -> Result<f64> {
        let h = 3.33 * scene::PARTICLE_DIAMETER;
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
    /// Settling rate of the sludge line from the time it has left its top fluid cell to
    /// the end [m/s] (NaN when it never left it).
    pub settling_rate: f64,
    /// Start of the measuring window [s].
    pub window_start: f64,
    /// Particles x DEM steps of the run, and its wall time [s] (fluid solve included).
    pub particle_steps: f64,
    pub wall_s: f64,
}

/// The coupled suspension at concentration `c` with `model` (and the placed concentration).
pub fn build(
    c: f64,
    model: CouplingModel,
    controls: SludgeControls,
) -> Result<(CoupledSimulation, f64)> {
    let d = scene::PARTICLE_DIAMETER;
    let h = 3.33 * d;
    let grid = scene::grid(controls.cells, h)?;
    let extent = grid.extent();
    let domain = Domain::new(
        [0.0; 3],
        extent,
        [Boundary::Periodic, Boundary::Periodic, Boundary::Destroy],
    )?;
    let mut dem = scene::dem_system(PARTICLE_DENSITY, domain, controls.dem_dt)?;
    // the quick tier's coarse step is refused by the default guard (2-5 % of T_Hertz);
    // settling contacts are slow (|v| < 0.1 m/s), so allow up to 10 % of T_Hertz there
    dem.set_params(
        dem.params()
            .with_hertz_fraction(dem.params().hertz_fraction().max(controls.dem_dt / 5e-5)),
    )?;
    let positions = place(c, extent, d, 1954 + (100.0 * c) as u64);
    for x in &positions {
        dem.add_particle(ParticleInit::at(*x, 0.5 * d, 0))?;
    }
    let placed = positions.len() as f64 * std::f64::consts::PI * d * d * d
        / 6.0
        / (extent[0] * extent[1] * extent[2]);
    let fluid = FluidSolver::new(
        grid,
        Boundaries::channel_z_walls(),
        scene::FLUID_DENSITY,
        scene::FLUID_VISCOSITY,
    )?;
    let settings = CouplingSettings {
        model,
        drag: SuspensionDragLaw::DiFelice,
        scheme: VoidFractionScheme::Divided,
        dem_steps_per_cfd_step: controls.dem_steps_per_cfd_step,
        velocity_sampling: VelocitySampling::Kernel,
    };
    Ok((CoupledSimulation::new(fluid, dem, settings)?, placed))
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
    let end_time = controls.end_time(c)?;
    let (mut sim, placed) = build(c, model, controls)?;
    let h = sim.fluid.grid.h;
    let count = sim.dem.particles().len();
    let top_count = ((0.005 * count as f64).round() as usize).max(MIN_TOP_COUNT);
    let mut line = Vec::new();
    let mut heights: Vec<f64> = Vec::with_capacity(count);
    let mut particle_steps = 0.0;
    while sim.time() < end_time {
        particle_steps += (sim.dem.particles().len() * controls.dem_steps_per_cfd_step) as f64;
        sim.step()?;
        heights.clear();
        heights.extend(sim.dem.particles().position.iter().map(|x| x[2]));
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
    let n = tail.len() as f64;
    let (mt, mz) = tail
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, z)| (a + t / n, b + z / n));
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (t, z) in tail {
        sxy += (t - mt) * (z - mz);
        sxx += (t - mt) * (t - mt);
    }
    let settling_rate = if tail.len() >= MIN_WINDOW_SAMPLES {
        -sxy / sxx
    } else {
        f64::NAN
    };
    Ok(SludgeRun {
        concentration_placed: placed,
        window_start: tail.first().map(|p| p.0).unwrap_or(f64::NAN),
        sludge_line: line,
        settling_rate,
        particle_steps,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Fewest CFD steps in the measuring window for a rate to be reported.
const MIN_WINDOW_SAMPLES: usize = 20;

/// Single-particle terminal velocity and Reynolds number, eqs 1.1-1.3.
fn single_particle() -> Result<(f64, f64)> {
    let sphere = proppant::correlations::SettlingSphere {
        particle_diameter: scene::PARTICLE_DIAMETER,
        particle_density: PARTICLE_DENSITY,
        fluid_density: scene::FLUID_DENSITY,
        fluid_viscosity: scene::FLUID_VISCOSITY,
        gravity: scene::GRAVITY,
    };
    let v_t = proppant::correlations::terminal_velocity(
        &sphere,
        proppant::correlations::SingleSphereDrag::DallaValle,
    )?;
    let re = scene::FLUID_DENSITY * v_t * scene::PARTICLE_DIAMETER / scene::FLUID_VISCOSITY;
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
         C = 10-50 %: periodic in x and y, no-slip fluid walls at top and bottom, particles \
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
        vec![Resolution::new("x/d=3.33", 3.33 * scene::PARTICLE_DIAMETER)]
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
            Tier::Full => &CONCENTRATIONS,
        };
        let label_c = |c: f64| format!("{}", (100.0 * c).round());
        let span = match concentrations {
            [one] => label_c(*one),
            [first, .., last] => format!("{}-{}", label_c(*first), label_c(*last)),
            [] => String::new(),
        };
        for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
            let mut errors = Vec::new();
            let mut wall_total = 0.0;
            let (mut steps_total, mut cost_wall) = (0.0, 0.0);
            for &c in concentrations {
                let case = format!("{}-C={}", model.label(), label_c(c));
                let run = settle(c, model, controls, progress, &case)?;
                let wall = run.wall_s;
                wall_total += wall;
                steps_total += run.particle_steps;
                cost_wall += wall;
                let reference = richardson_zaki_rate(run.concentration_placed)?;
                let m = Measurement::reported(&case, "settling-rate", run.settling_rate, reference)
                    .with_wall_s(wall);
                errors.push(m.error_pct);
                out.measurements.push(m);
                fig = fig.with_series(Series::new(
                    case.clone(),
                    run.sludge_line.clone(),
                    SeriesStyle::Line,
                ));
                let end = run.sludge_line.last().map(|p| p.0).unwrap_or(0.0);
                out.notes.push(format!(
                    "{case}: placed C = {:.3}, sludge-line rate {:.4e} m/s (fitted over {:.3}-{:.3} s, after \
                     the line left its top cell) vs Richardson-Zaki {:.4e} m/s",
                    run.concentration_placed, run.settling_rate, run.window_start, end, reference
                ));
            }
            let mean = errors.iter().sum::<f64>() / errors.len() as f64;
            let bar = match model {
                CouplingModel::ModelA => MODEL_A_MEAN_BAR_PCT,
                CouplingModel::ModelB => MODEL_B_MEAN_BAR_PCT,
            };
            out.measurements.push(
                Measurement::absolute(
                    format!("{}-mean-C={span}", model.label()),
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
                    format!("{}-C={span}", model.label()),
                    "coupled-ns-per-particle-step-abs",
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
