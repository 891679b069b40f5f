//! `terminal-velocity` (seed section 4.2.2.1, Figs 4.1 and 4.2): one 0.5 mm particle of
//! density 2400 kg/m^3 settling from rest in the 8 mm box of section 4.2.1, at mesh
//! ratios x_cfd/d = 1.0 ... 6.66, with Model A and B, Di Felice and Koch-Hill drag and the
//! three void-fraction schemes, against the terminal velocity of eqs 1.1-1.3.
//!
//! Set-up, references, bars and cost: `validation/benchmarks/terminal_velocity/README.md`.

use crate::setups::unresolved_scene as scene;
use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::coupling::unresolved::{SuspensionDragLaw, VoidFractionScheme};
use proppant::scene::schema::{Coupling, CouplingModel, VelocitySampling};
use proppant::scene::Scene;
use proppant::Result;
use rayon::prelude::*;

/// The benchmark's scene (one quick-tier case), read as `proppant run` reads it.
pub const SCENE: &str = include_str!("scene.toml");
/// Its path from the repository root (named in errors, and what `proppant check` accepts).
pub const SCENE_FILE: &str = "validation/benchmarks/terminal_velocity/scene.toml";

/// Particle diameter of the scene [m] (Table 4.1; the cell size is x/d times this).
pub const PARTICLE_DIAMETER: f64 = 500e-6;
/// Length of the seed's box [m] (each grid covers at least this, whole cells).
const BOX: f64 = 8e-3;
/// Gate: the project's schemes (Di Felice, divided with the smoothed sampling and the
/// smoothed scheme) within 1 % for x/d 1.67-6.66, both models (issue 17).
const DIFELICE_TOLERANCE_PCT: f64 = 1.0;
/// Gate: smoothed scheme at x/d = 1.0 within 3 %, and stable.
const FINE_TOLERANCE_PCT: f64 = 3.0;
/// Gate: velocity standard deviation over the last half below 1 % of its mean.
const STABILITY_TOLERANCE_PCT: f64 = 1.0;
/// The seed's own mean errors at x_cfd/d = 3.2 (section 4.2.2.1, Fig 4.2) [%]: the bars of
/// the seed's scheme (the divided void fraction, cell values) and of its kernel-sampled
/// variant, Model A and B.
const SEED_DIFELICE_A_PCT: f64 = 1.7;
const SEED_DIFELICE_B_PCT: f64 = 1.3;
const SEED_KOCHHILL_A_PCT: f64 = 1.8;
const SEED_KOCHHILL_B_PCT: f64 = 12.3;

/// The time series of one settling run.
#[derive(Debug, Clone)]
pub struct SettlingRun {
    pub time: Vec<f64>,
    /// Downward speed -v_z [m/s].
    pub speed: Vec<f64>,
    /// Mean speed over the last half of the run [m/s].
    pub mean_speed: f64,
    /// Standard deviation of the speed over the last half, relative to its mean.
    pub relative_std: f64,
    /// Mean downward fluid velocity the particle sampled for its drag over the last half,
    /// relative to its mean speed: the fluid is otherwise at rest, so this is the
    /// particle's self-induced velocity (its own reaction force moving the fluid it samples).
    pub self_induced_ratio: f64,
}

/// Time integration of a settling run.
#[derive(Debug, Clone, Copy)]
pub struct SettlingControls {
    pub dem_dt: f64,
    pub dem_steps_per_cfd_step: usize,
    /// End time [s] (the run also stops when the particle centre is below `stop_height`).
    pub end_time: f64,
    pub stop_height: f64,
}

impl SettlingControls {
    /// The seed's: DEM dt 2e-7 s, interval 100.
    pub fn full() -> Self {
        Self {
            dem_dt: 2e-7,
            dem_steps_per_cfd_step: 100,
            end_time: 0.14,
            stop_height: 1.5e-3,
        }
    }
    /// Quick tier (the scene file's): a CFD step of 2e-4 s (CFL ~ 0.015 at x/d = 1, ~50
    /// steps per particle response time); the DEM dt is free here (no contacts).
    pub fn quick() -> Self {
        Self {
            dem_dt: 1e-6,
            dem_steps_per_cfd_step: 200,
            end_time: 0.12,
            stop_height: 1.5e-3,
        }
    }
}

/// The benchmark's scene at mesh ratio `x_over_d` for `case` and `controls`: cells of
/// x/d times the diameter over a box of whole cells covering 8 mm, the particle at rest at
/// the box centre 1 mm below the top.
pub fn settling_scene(x_over_d: f64, case: &Case, controls: SettlingControls) -> Result<Scene> {
    let mut s = scene::parse(SCENE, SCENE_FILE)?;
    let side = scene::set_cubic_grid(&mut s, x_over_d * PARTICLE_DIAMETER, BOX)?;
    let group = s.particles.first_mut().ok_or_else(|| {
        proppant::Error::Fault("the terminal-velocity scene has no particle".into())
    })?;
    group.positions = vec![[0.5 * side, 0.5 * side, side - 1e-3]];
    scene::set_time_steps(&mut s, controls.dem_dt, controls.dem_steps_per_cfd_step)?;
    s.time.end = controls.end_time;
    if let Coupling::Unresolved {
        model,
        drag,
        void_fraction,
        velocity_sampling,
        ..
    } = scene::unresolved_section(&mut s)?
    {
        *model = case.model;
        *drag = case.drag;
        *void_fraction = case.scheme;
        *velocity_sampling = case.sampling;
    }
    Ok(s)
}

/// Settle the particle of `s` (built through `proppant::scene::build`, stepped as `proppant
/// run` steps it) until the scene's end time or until its centre is below `stop_height`.
pub fn settle(
    s: &Scene,
    stop_height: f64,
    progress: &dyn Progress,
    case: &str,
) -> Result<SettlingRun> {
    let mut sim = scene::build(s, SCENE_FILE)?;
    let end_time = s.time.end;
    let mut time = Vec::new();
    let mut speed = Vec::new();
    let mut sampled = Vec::new();
    while scene::running(&sim) {
        sim.step()?;
        let p = scene::dem(&sim)?.particles();
        time.push(sim.time());
        speed.push(-p.velocity[0][2]);
        // the fluid velocity the drag used, from the fluid after this step's CFD solve
        sampled.push(-scene::coupling(&sim)?.sampled_velocities()[0][2]);
        if p.position[0][2] < stop_height {
            break;
        }
        progress.update(case, sim.time() / end_time);
    }
    Ok(settling_statistics(time, speed, &sampled))
}

/// The statistics of a settling series (one sample per CFD step, the initial state
/// excluded): mean and relative standard deviation of the speed over the last half, and the
/// mean sampled fluid velocity over that half relative to the mean speed.
pub fn settling_statistics(time: Vec<f64>, speed: Vec<f64>, sampled: &[f64]) -> SettlingRun {
    let half = time.len() / 2;
    let tail = &speed[half..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let var = tail.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / tail.len() as f64;
    let sampled_mean = sampled[half..].iter().sum::<f64>() / tail.len() as f64;
    SettlingRun {
        time,
        speed,
        mean_speed: mean,
        relative_std: var.sqrt() / mean.abs(),
        self_induced_ratio: sampled_mean / mean,
    }
}

/// Reference terminal velocity, eqs 1.1-1.3 (Dalla Valle C_D), of the scene's particle.
pub fn reference_terminal_velocity() -> Result<f64> {
    let sphere = scene::settling_sphere(&scene::parse(SCENE, SCENE_FILE)?)?;
    proppant::correlations::terminal_velocity(
        &sphere,
        proppant::correlations::SingleSphereDrag::DallaValle,
    )
}

/// One case of the matrix: coupling model, drag law, void-fraction scheme and the fluid
/// sampling of the drag (`velocity_sampling` of the scene).
#[derive(Debug, Clone, Copy)]
pub struct Case {
    pub model: CouplingModel,
    pub drag: SuspensionDragLaw,
    pub scheme: VoidFractionScheme,
    /// `Cell` for the divided scheme (the seed's: the values of the centre's cell, CFDEM's
    /// `interpolation off`), `Kernel` (the library default: the scheme's own weights; named
    /// `-kernel-sampling` on the divided scheme) or `Smoothed` (the Gaussian of width 3 d,
    /// named `-smoothed-sampling`).
    pub sampling: VelocitySampling,
}

impl Case {
    /// The case as its scheme is published: the divided scheme with the cell values (the
    /// seed's and CFDEM's), the centre and smoothed schemes with their own weights.
    fn new(model: CouplingModel, drag: SuspensionDragLaw, scheme: VoidFractionScheme) -> Self {
        Self {
            model,
            drag,
            scheme,
            sampling: match scheme {
                VoidFractionScheme::Divided => VelocitySampling::Cell,
                _ => VelocitySampling::Kernel,
            },
        }
    }

    fn kernel_sampling(self) -> Self {
        Self {
            sampling: VelocitySampling::Kernel,
            ..self
        }
    }

    fn smoothed_sampling(self) -> Self {
        Self {
            sampling: VelocitySampling::Smoothed,
            ..self
        }
    }

    /// `<model>-<drag>-<scheme>`, plus `-kernel-sampling` / `-smoothed-sampling` for a
    /// sampling other than the scheme's published one.
    pub fn label(&self) -> String {
        let model = match self.model {
            CouplingModel::A => "model-a",
            CouplingModel::B => "model-b",
        };
        format!(
            "{model}-{}-{}{}",
            self.drag.label(),
            self.scheme.label(),
            match (self.scheme, self.sampling) {
                (VoidFractionScheme::Divided, VelocitySampling::Cell) => "",
                (VoidFractionScheme::Divided, VelocitySampling::Kernel) => "-kernel-sampling",
                (_, VelocitySampling::Cell) => "-cell-sampling",
                (_, VelocitySampling::Kernel) => "",
                (_, VelocitySampling::Smoothed) => "-smoothed-sampling",
            }
        )
    }

    /// The bar for this case at `x_over_d` (percent), or None (a diagnostic row).
    fn tolerance_pct(&self, x_over_d: f64) -> Option<f64> {
        let coarse = x_over_d > 1.5;
        let model_a = self.model == CouplingModel::A;
        match (self.drag, self.scheme, self.sampling) {
            // the seed's scheme against the seed's own errors (x/d = 3.2; Fig 4.1 calls 1.67-6.66
            // as accurate); x/d = 1.0 is the mesh the seed reports to overestimate and oscillate
            (
                SuspensionDragLaw::DiFelice,
                VoidFractionScheme::Divided,
                VelocitySampling::Cell | VelocitySampling::Kernel,
            ) if coarse => Some(if model_a {
                SEED_DIFELICE_A_PCT
            } else {
                SEED_DIFELICE_B_PCT
            }),
            // the project's schemes: 1 % (issue 17), the smoothed scheme 3 % at x/d = 1.0
            (
                SuspensionDragLaw::DiFelice,
                VoidFractionScheme::Divided,
                VelocitySampling::Smoothed,
            ) if coarse => Some(DIFELICE_TOLERANCE_PCT),
            (SuspensionDragLaw::DiFelice, VoidFractionScheme::Smoothed { .. }, _) if coarse => {
                Some(DIFELICE_TOLERANCE_PCT)
            }
            (SuspensionDragLaw::DiFelice, VoidFractionScheme::Smoothed { .. }, _) => {
                Some(FINE_TOLERANCE_PCT)
            }
            // Koch-Hill with the divided void fraction: the seed's own Koch-Hill errors
            (SuspensionDragLaw::KochHill, VoidFractionScheme::Divided, _) if coarse => {
                Some(if model_a {
                    SEED_KOCHHILL_A_PCT
                } else {
                    SEED_KOCHHILL_B_PCT
                })
            }
            _ => None,
        }
    }
}

const MODELS: [CouplingModel; 2] = [CouplingModel::A, CouplingModel::B];

/// The cases run at `x_over_d`, the same in both tiers (the full tier runs them at the
/// seed's time steps): at every x/d from 1.67 up Di Felice with the divided scheme (cell,
/// kernel and smoothed sampling) and the smoothed scheme, both models; at x/d = 1.0 the
/// smoothed scheme (both models) and the centre scheme (Model A, the seed's oscillation, a
/// diagnostic); at x/d = 3.33 Koch-Hill with the divided scheme (cell and smoothed sampling).
/// The full tier once ran every model x drag x scheme x sampling (96 cases): its x/d = 1.0
/// cases alone took 45-160 s each on the shared machine, past the tier's 150 minutes.
fn cases(x_over_d: f64) -> Vec<Case> {
    let divided = VoidFractionScheme::Divided;
    let smoothed = VoidFractionScheme::smoothed();
    let mut out = Vec::new();
    let fine = x_over_d < 1.5;
    let difelice = SuspensionDragLaw::DiFelice;
    for model in MODELS {
        if !fine {
            out.push(Case::new(model, difelice, divided));
            out.push(Case::new(model, difelice, divided).kernel_sampling());
            out.push(Case::new(model, difelice, divided).smoothed_sampling());
        }
        out.push(Case::new(model, difelice, smoothed));
    }
    if fine {
        out.push(Case::new(
            CouplingModel::A,
            difelice,
            VoidFractionScheme::Centre,
        ));
    }
    if (x_over_d - 3.33).abs() < 1e-9 {
        for model in MODELS {
            let kh = Case::new(model, SuspensionDragLaw::KochHill, divided);
            out.push(kh);
            out.push(kh.smoothed_sampling());
        }
    }
    out
}

/// `terminal-velocity`.
pub struct TerminalVelocity;

impl Benchmark for TerminalVelocity {
    fn name(&self) -> &'static str {
        "terminal-velocity"
    }
    fn seed_section(&self) -> &'static str {
        "4.2.2.1, Figs 4.1-4.2"
    }
    fn description(&self) -> &'static str {
        "A single 0.5 mm sphere (2400 kg/m^3) settles from rest through the ~8 mm box of \
         section 4.2.1 (no-slip floor, slip sides, open top; each grid covers the box with \
         whole cells) under the unresolved coupling, for mesh ratios x_cfd/d = 1.0-6.66, \
         Model A and B, Di Felice and Koch-Hill drag and the centre, divided and smoothed \
         void-fraction schemes. The mean settling speed over the last half of the fall is \
         compared with the terminal velocity of eqs 1.1-1.3 (Dalla Valle C_D); its standard \
         deviation over that half measures stability."
    }
    fn references(&self) -> Vec<Reference> {
        vec![Reference::new(
            "terminal velocity, seed eqs 1.1-1.3 with Dalla Valle's C_D (eq 1.3)",
            "computed by proppant::correlations::terminal_velocity (cf. \
             reference-data/terminal_velocity_single_sphere_computed.csv)",
        )]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        let ratios: &[(&str, f64)] = match tier {
            Tier::Quick | Tier::Full => &[
                ("1.0", 1.0),
                ("1.67", 1.67),
                ("2.5", 2.5),
                ("3.33", 3.33),
                ("5.0", 5.0),
                ("6.66", 6.66),
            ],
        };
        ratios
            .iter()
            .map(|(label, r)| Resolution::new(format!("x/d={label}"), r * PARTICLE_DIAMETER))
            .collect()
    }
    fn run(
        &self,
        tier: Tier,
        resolution: &Resolution,
        progress: &dyn Progress,
    ) -> Result<RunOutput> {
        let x_over_d = resolution.size / PARTICLE_DIAMETER;
        let controls = match tier {
            Tier::Quick => SettlingControls::quick(),
            Tier::Full => SettlingControls::full(),
        };
        let v_t = reference_terminal_velocity()?;
        let mut out = RunOutput::default();
        let mut fig = Figure::new(
            &format!("settling-{}", resolution.label.replace('/', "-")),
            &format!("Settling speed, {} (cf. seed Fig 4.1)", resolution.label),
            "time [s]",
            "settling speed [m/s]",
        );
        // the cases are independent runs: run them side by side on the thread pool (each
        // case's own result does not depend on it; its wall time then includes sharing the
        // cores), and report them in the cases' order
        let runs: Vec<Result<(Case, SettlingRun, f64)>> = cases(x_over_d)
            .into_par_iter()
            .map(|case| {
                let started = std::time::Instant::now();
                let s = settling_scene(x_over_d, &case, controls)?;
                let run = settle(&s, controls.stop_height, progress, &case.label())?;
                Ok((case, run, started.elapsed().as_secs_f64()))
            })
            .collect();
        for outcome in runs {
            let (case, run, wall) = outcome?;
            let label = case.label();
            let row = match case.tolerance_pct(x_over_d) {
                Some(t) => {
                    Measurement::relative(&label, "terminal-velocity", run.mean_speed, v_t, t)
                }
                None => Measurement::reported(
                    &label,
                    "diagnostic: terminal-velocity",
                    run.mean_speed,
                    v_t,
                ),
            };
            out.measurements.push(row.with_wall_s(wall));
            // stability: gated for the smoothed scheme at x/d = 1.0 (the seed's oscillating mesh)
            let stability_gated = x_over_d < 1.5
                && case.drag == SuspensionDragLaw::DiFelice
                && matches!(case.scheme, VoidFractionScheme::Smoothed { .. });
            out.measurements.push(
                if stability_gated {
                    Measurement::absolute(
                        &label,
                        "relative-std-abs",
                        run.relative_std,
                        0.0,
                        STABILITY_TOLERANCE_PCT / 100.0,
                    )
                } else {
                    Measurement::absolute(
                        &label,
                        "diagnostic: relative-std-abs",
                        run.relative_std,
                        0.0,
                        f64::INFINITY,
                    )
                }
                .with_wall_s(wall),
            );
            // diagnosis of the error: the self-induced velocity (the undisturbed fluid is at rest)
            out.measurements.push(
                Measurement::absolute(
                    &label,
                    "diagnostic: self-induced-velocity-ratio-abs",
                    run.self_induced_ratio,
                    0.0,
                    f64::INFINITY,
                )
                .with_wall_s(wall),
            );
            if case.model == CouplingModel::A || tier == Tier::Quick {
                let stride = (run.time.len() / 200).max(1);
                let pts = run
                    .time
                    .iter()
                    .zip(&run.speed)
                    .step_by(stride)
                    .map(|(t, v)| (*t, *v))
                    .collect();
                fig = fig.with_series(Series::new(label.clone(), pts, SeriesStyle::Line));
            }
        }
        let t_end = controls.end_time;
        fig = fig.with_series(Series::new(
            "eqs 1.1-1.3",
            vec![(0.0, v_t), (t_end, v_t)],
            SeriesStyle::Dashed,
        ));
        out.figures.push(fig);
        if x_over_d > 1.5 && x_over_d < 1.7 {
            out.notes.push(NOTE.to_string());
        }
        Ok(out)
    }
    /// The seed's mean errors against eqs 1.1-1.3 at x/d = 3.2 (section 4.2.2.1, Fig 4.2),
    /// for every sampling/scheme option of each model and drag law.
    fn seed_errors(&self) -> Vec<crate::SeedError> {
        let text = "seed 4.2.2.1 (Fig 4.2, x/d = 3.2): \"Di Felice drag model was found to have a mean \
                    error of 1.7 and 1.3 % [...] for Model A and Model B, respectively. The Koch and \
                    Hill drag model had a 1.8 and 12.3 % mean error for Model A and Model B\"";
        [
            (
                "model-a-difelice",
                "Model A, Di Felice, mean at x/d = 3.2",
                1.7,
            ),
            (
                "model-b-difelice",
                "Model B, Di Felice, mean at x/d = 3.2",
                1.3,
            ),
            (
                "model-a-kochhill",
                "Model A, Koch-Hill, mean at x/d = 3.2",
                1.8,
            ),
            (
                "model-b-kochhill",
                "Model B, Koch-Hill, mean at x/d = 3.2",
                12.3,
            ),
        ]
        .iter()
        .map(|(case, what, e)| crate::SeedError::new(case, "terminal-velocity", what, *e, text))
        .collect()
    }
    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "error-vs-mesh-ratio",
            "Terminal velocity error against x_cfd/d (cf. seed Figs 4.1-4.2)",
            "x_cfd / d",
            "error [%]",
        );
        let mut labels: Vec<&str> = rows
            .iter()
            .filter(|r| r.metric.ends_with("terminal-velocity"))
            .map(|r| r.case.as_str())
            .collect();
        labels.sort();
        labels.dedup();
        for label in labels {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.metric.ends_with("terminal-velocity") && r.case == label)
                .filter_map(|r| {
                    let x: f64 = r.resolution.trim_start_matches("x/d=").parse().ok()?;
                    Some((x, 100.0 * (r.value - r.reference) / r.reference))
                })
                .collect();
            fig = fig.with_series(Series::new(label, pts, SeriesStyle::LineMarkers));
        }
        vec![fig]
    }
}

const NOTE: &str = "Divided scheme and the self-induced velocity. The 29 satellite points \
    reach 0.91 R = 0.23 mm from the centre, so the particle's reaction lands in 1-8 cells, and \
    sampling those same cells (as CFDEM does) reads the velocity its own force gave them: it \
    grows while the particle stays in a cell (residence h/v_t = 0.02-0.09 s, far below the \
    diffusion time h^2/nu = 0.23-3.7 s) and drops at each z face (a sawtooth). Where the track \
    sits explains the non-monotone errors: the box centre lies on a cell face at x/d = 1.67 \
    (10 cells) and 5.0 (4 cells), so the force is shared by 2 x 2 columns, and at a cell \
    centre at 2.5 (7), 3.33 (5) and 6.66 (3), one column. The divided scheme with the library's \
    default kernel sampling (rows `-divided-kernel-sampling`; Model A): self-induced ratio 0.10 / 0.14 / 0.078 / 0.008 / 0.016 and error 5.6 / 10.4 / \
    6.2 / 0.5 / 1.3 % at x/d = 1.67 / 2.5 / 3.33 / 5.0 / 6.66 (2.5 and 5.0 measured with the \
    quick controls outside the tier). The seed's own cell values (rows `-divided`) are as fast: \
    8.1 / 10.2 / 6.1 / 1.1 / 1.3 % (Model A). The `-divided-smoothed-sampling` rows use the filtered \
    sampling of `VelocitySampling::Smoothed` (scene: velocity_sampling = smoothed) (drag velocity and alpha_f from a Gaussian of sigma = 3 d; \
    the force still goes back with the 29-point weights; Balachandar, Liu & Lakhote 2019): \
    ratio ~0.012 at 1.67-3.33 and 0.008 at 6.66, errors 0.4-0.95 % (2.5: 0.5 % A, 1.05 % B; \
    5.0: 0.4 %). Filtering the velocity alone is not enough: the particle's own volume in \
    the divided alpha_f (0.97-0.99) then raises the Di Felice voidage factor and the errors \
    are -4.0 / -4.0 / -1.1 / +0.3 / +0.5 % (Model A). The width is not fitted to these rows: \
    it is the smoothed scheme's default (3 d), itself chosen earlier on this benchmark; the \
    result depends on it (sigma = d: 4-7 % at 1.67-3.33; 2 d: 1.7-2.5 %). Not adopted: \
    steady-Stokes corrections (Horwitz & Mani 2016; Esmaily & Horwitz 2018, divide the Stokes \
    drag by 1 - 0.75 d/h) predict 22 % at 3.33 against the measured 7.8 % (the particle \
    leaves a cell long before its disturbance is steady), and an unsteady regularised- \
    Stokeslet estimate (Balachandar et al. 2019 / Evrard et al. 2024) is off by up to a \
    factor 2.7. With the smoothed sampling Koch-Hill is 21 % fast (14 % with the default \
    sampling, where the particle's own alpha_f raised its drag).";
