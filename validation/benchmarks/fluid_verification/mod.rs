//! `fluid-verification`: the incompressible Navier-Stokes solver (seed 3.1.2)
//! against exact solutions (plane Poiseuille, Taylor-Green) and the lid-driven
//! cavity tables of Ghia, Ghia & Shin (1982), plus masked-wall equivalence and
//! divergence after projection, each at three or more resolutions.
//!
//! Each case is a scene file of this folder (`*.toml`), built with
//! `proppant::scene::build` at the resolution the case varies and stepped by the
//! `Simulation` driver as `proppant run` steps it (Taylor-Green: built from its scene,
//! stepped by `FluidSolver::step`; see the README). The case functions are public so the
//! integration tests run the same code.
//!
//! Set-up, references, bars and cost: `validation/benchmarks/fluid_verification/README.md`.

use crate::{
    Benchmark, Figure, Measurement, Progress, Reference, Resolution, Row, RunOutput, Series,
    SeriesStyle, Tier,
};
use proppant::fluid::FluidSolver;
use proppant::scene::schema::Region;
use proppant::scene::{Scene, Simulation};
use proppant::{Error, Result};
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

/// Ghia, Ghia & Shin (1982) Tables I-II (Re 100 and 1000), with its source header.
pub const GHIA_CSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../reference-data/ghia1982_cavity_centrelines.csv"
));

/// A scene file of this folder: (path from the repository root, its text).
macro_rules! scene_file {
    ($name:literal) => {
        (
            concat!("validation/benchmarks/fluid_verification/", $name),
            include_str!($name),
        )
    };
}

/// What a case run returns besides its metrics.
#[derive(Debug, Clone, Default)]
pub struct CaseResult {
    pub measurements: Vec<Measurement>,
    pub figures: Vec<Figure>,
    pub wall_s: f64,
    /// Largest max|div u| h / U_ref after any projection of the run.
    pub max_divergence_normalised: f64,
    pub steps: u64,
}

/// The case scenes of this folder (path from the repository root, text).
const POISEUILLE_PERIODIC: (&str, &str) = scene_file!("poiseuille_periodic.toml");
const POISEUILLE_INLET_OUTLET: (&str, &str) = scene_file!("poiseuille_inlet_outlet.toml");
const MASKED_WALLS_BOUNDARY: (&str, &str) = scene_file!("masked_walls_boundary.toml");
const MASKED_WALLS_MASK: (&str, &str) = scene_file!("masked_walls_mask.toml");
const STAIRCASE_MASS: (&str, &str) = scene_file!("staircase_mass.toml");
const TAYLOR_GREEN: (&str, &str) = scene_file!("taylor_green.toml");
const CAVITY_RE100: (&str, &str) = scene_file!("cavity_re100.toml");
const CAVITY_RE1000: (&str, &str) = scene_file!("cavity_re1000.toml");

/// Parse a case scene, let `vary` set the resolution (the parameter the case varies),
/// validate it again and build it as `proppant run` does.
fn build_case(file: (&str, &str), vary: impl FnOnce(&mut Scene)) -> Result<Simulation> {
    let (path, text) = file;
    let mut scene = Scene::from_toml_str(text, path)?;
    vary(&mut scene);
    proppant::scene::validate::validate(&scene, path)?;
    proppant::scene::build(&scene, Path::new(path))
}

/// The fluid of a built case scene.
fn fluid(sim: &Simulation) -> Result<&FluidSolver> {
    sim.fluid()
        .ok_or_else(|| Error::Fault("the fluid-verification scene has no [fluid]".into()))
}

/// Whether `proppant run` would take another step (its end test, `src/scene/run.rs`).
fn running(sim: &Simulation) -> bool {
    sim.time() < sim.scene().time.end - 1e-6 * sim.dt()
}

/// One driver step (`Simulation::step`, the step of `proppant run`), then the largest
/// max|div u| h / U so far: the divergence left after the step's projection, as the
/// step's own report gives it (`ProjectionReport::max_divergence_normalised`).
fn step_tracked(sim: &mut Simulation, worst: &mut f64) -> Result<()> {
    sim.step()?;
    let report = sim
        .last_fluid_step()
        .ok_or_else(|| Error::Fault("a fluid-verification step gave no fluid report".into()))?;
    *worst = worst.max(report.projection.max_divergence_normalised);
    Ok(())
}

/// Centre-line value of a profile sampled at cell centres `z_k = (k + 1/2) h`:
/// the quadratic through the three samples nearest the centre (exact for the discrete
/// Poiseuille profile, which is a parabola plus a constant).
pub fn centre_quadratic(profile: &[f64], h: f64, centre: f64) -> f64 {
    let n = profile.len();
    let k0 = (((centre / h) - 0.5).round() as isize).clamp(1, n as isize - 2) as usize;
    let xs = [k0 - 1, k0, k0 + 1].map(|k| (k as f64 + 0.5) * h);
    let ys = [profile[k0 - 1], profile[k0], profile[k0 + 1]];
    let mut v = 0.0;
    for a in 0..3 {
        let mut l = 1.0;
        for b in 0..3 {
            if a != b {
                l *= (centre - xs[b]) / (xs[a] - xs[b]);
            }
        }
        v += ys[a] * l;
    }
    v
}

/// u_x(z) averaged over x and y at each cell-centre height of a solver.
fn profile_z(s: &FluidSolver, i_plane: Option<usize>) -> Vec<f64> {
    let g = *s.grid();
    let u = &s.velocity()[0];
    (0..g.nz)
        .map(|k| {
            let (mut sum, mut m) = (0.0, 0);
            for j in 0..g.ny {
                let is: Vec<usize> = match i_plane {
                    Some(i) => vec![i],
                    None => (0..g.nx).collect(),
                };
                for i in is {
                    sum += u.get(i, j, k);
                    m += 1;
                }
            }
            sum / m as f64
        })
        .collect()
}

/// Relative L2 error of a profile against the exact Poiseuille parabola of the same mean.
fn poiseuille_l2(profile: &[f64], h: f64, gap: f64, offset: f64, u_mean: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (k, u) in profile.iter().enumerate() {
        let s = ((k as f64 + 0.5) * h - offset) / gap;
        // plane Poiseuille u = 6 U s (1 - s)
        let exact = 6.0 * u_mean * s * (1.0 - s);
        num += (u - exact).powi(2);
        den += exact * exact;
    }
    (num / den).sqrt()
}

/// Plane Poiseuille, periodic in x and y, no-slip walls at z = 0 and a = 1 mm, held at
/// u_mean = 0.3 m/s by mean-velocity forcing (Re = u_mean a / nu = 10), from plug flow
/// to steady state (1.5 viscous times a^2/nu).
pub fn poiseuille_periodic(cells_across: usize, progress: &dyn Progress) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (a, u_mean, re) = (1e-3, 0.3, 10.0);
    let h = a / cells_across as f64;
    let nu = u_mean * a / re;
    // the scene (poiseuille_periodic.toml) at 4 x 1 x N cells; its end time 1.5 a^2/nu is
    // ample: the slowest zero-mean mode decays as exp(-80.8 nu t / a^2)
    let mut sim = build_case(POISEUILLE_PERIODIC, |sc| {
        sc.domain.size = [4.0 * h, h, a];
        if let Some(f) = &mut sc.fluid {
            f.cell_size = h;
        }
    })?;
    let t_end = sim.scene().time.end;
    let mut worst: f64 = 0.0;
    while running(&sim) {
        step_tracked(&mut sim, &mut worst)?;
        progress.update("poiseuille-periodic", sim.time() / t_end);
    }
    let s = fluid(&sim)?;
    let prof = profile_z(s, None);
    let uc = centre_quadratic(&prof, h, 0.5 * a);
    let l2 = poiseuille_l2(&prof, h, a, 0.0, u_mean);
    // dp/dx of plane Poiseuille: 12 mu U / a^2 (as a forcing acceleration: 12 nu U / a^2)
    let g_exact = 12.0 * nu * u_mean / (a * a);
    let wall = t0.elapsed().as_secs_f64();
    let case = "poiseuille-periodic";
    let gate = if cells_across >= 20 {
        0.5
    } else {
        f64::INFINITY
    };
    let mut ms = vec![
        Measurement::relative(
            case,
            "poiseuille_centreline_velocity_over_u_mean",
            uc / u_mean,
            1.5,
            gate,
        ),
        Measurement::reported(case, "poiseuille_l2_error_rel", l2, 0.0),
        Measurement::reported(
            case,
            "poiseuille_forcing_pressure_gradient_over_12_nu_U_per_a2",
            s.forcing_acceleration() / g_exact,
            1.0,
        ),
        Measurement::absolute(case, "divergence_max_abs_h_over_U", worst, 0.0, 1e-8),
    ];
    for m in &mut ms {
        m.wall_s = Some(wall);
    }
    // L2 value as an error row: reference 0 -> use absolute with no gate
    ms[1] = Measurement::absolute(case, "poiseuille_l2_error_rel_abs", l2, 0.0, f64::INFINITY)
        .with_wall_s(wall);
    Ok(CaseResult {
        measurements: ms,
        figures: vec![],
        wall_s: wall,
        max_divergence_normalised: worst,
        steps: s.steps(),
    })
}

/// Plane channel with a uniform inlet (x_min), zero-gradient outlet at p = 0 (x_max), walls
/// at z = 0 and a; length 4a, Re = u_mean a / nu = 2; the developed profile is sampled at
/// x = 3a after 3 viscous times (slowest mode exp(-pi^2 nu t / a^2)).
pub fn poiseuille_inlet_outlet(cells_across: usize, progress: &dyn Progress) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (a, u_mean, re, rho) = (1e-3, 0.01, 2.0, 1000.0);
    let h = a / cells_across as f64;
    let nu = u_mean * a / re;
    // the scene (poiseuille_inlet_outlet.toml) at 4N x 1 x N cells, to 3 a^2/nu
    let mut sim = build_case(POISEUILLE_INLET_OUTLET, |sc| {
        sc.domain.size = [4.0 * a, h, a];
        if let Some(f) = &mut sc.fluid {
            f.cell_size = h;
        }
    })?;
    let t_end = sim.scene().time.end;
    let mut worst: f64 = 0.0;
    while running(&sim) {
        step_tracked(&mut sim, &mut worst)?;
        progress.update("poiseuille-inlet-outlet", sim.time() / t_end);
    }
    let s = fluid(&sim)?;
    let prof = profile_z(s, Some(3 * cells_across));
    let uc = centre_quadratic(&prof, h, 0.5 * a);
    let l2 = poiseuille_l2(&prof, h, a, 0.0, u_mean);
    // developed-flow pressure gradient between x = 2a and x = 3a vs 12 mu U / a^2
    let dpdx = (s.mean_pressure_x(2 * cells_across) - s.mean_pressure_x(3 * cells_across)) / a;
    let dpdx_exact = 12.0 * rho * nu * u_mean / (a * a);
    // mass: inflow vs outflow
    let q_in = s.flow_rate(0, 0);
    let q_out = s.flow_rate(0, 4 * cells_across);
    let wall = t0.elapsed().as_secs_f64();
    let case = "poiseuille-inlet-outlet";
    let gate = if cells_across >= 20 {
        0.5
    } else {
        f64::INFINITY
    };
    let ms = vec![
        Measurement::relative(
            case,
            "poiseuille_centreline_velocity_over_u_mean",
            uc / u_mean,
            1.5,
            gate,
        ),
        Measurement::absolute(case, "poiseuille_l2_error_rel_abs", l2, 0.0, f64::INFINITY),
        Measurement::reported(
            case,
            "poiseuille_dpdx_over_12_mu_U_per_a2",
            dpdx / dpdx_exact,
            1.0,
        ),
        Measurement::absolute(
            case,
            "divergence_outflow_minus_inflow_abs_rel",
            (q_out - q_in).abs() / q_in.abs(),
            0.0,
            1e-8,
        ),
        Measurement::absolute(case, "divergence_max_abs_h_over_U", worst, 0.0, 1e-8),
    ]
    .into_iter()
    .map(|m| m.with_wall_s(wall))
    .collect();
    Ok(CaseResult {
        measurements: ms,
        figures: vec![],
        wall_s: wall,
        max_divergence_normalised: worst,
        steps: s.steps(),
    })
}

/// Flow rate per unit width of a channel of gap a driven by a body acceleration, walls made
/// either by boundaries (`masked = false`) or by solid cells inside a taller box (3 solid
/// layers below and above). Returns (flow rate per width [m^2/s], max divergence).
pub fn body_force_channel(cells_across: usize, masked: bool) -> Result<(f64, f64, f64)> {
    let a = 1e-3;
    let h = a / cells_across as f64;
    // the scenes masked_walls_{boundary,mask}.toml at 4 x 1 x (N + 6) cells: 3 solid layers
    // below and above the gap in the masked one; driven by the body acceleration
    // G = 12 nu U / a^2 (u_mean = U = 0.1 m/s) from rest to 3 a^2/nu (the slowest mode
    // decays as exp(-pi^2 nu t / a^2))
    let pad = 3.0 * h;
    let file = if masked {
        MASKED_WALLS_MASK
    } else {
        MASKED_WALLS_BOUNDARY
    };
    let mut sim = build_case(file, |sc| {
        let lz = if masked { a + 2.0 * pad } else { a };
        sc.domain.size = [4.0 * h, h, lz];
        if let Some(f) = &mut sc.fluid {
            f.cell_size = h;
            if masked {
                let (x, y) = (4.0 * h, h);
                f.solids = vec![
                    Region {
                        min: [0.0; 3],
                        max: [x, y, pad],
                    },
                    Region {
                        min: [0.0, 0.0, pad + a],
                        max: [x, y, lz],
                    },
                ];
            }
        }
    })?;
    let mut worst: f64 = 0.0;
    while running(&sim) {
        step_tracked(&mut sim, &mut worst)?;
    }
    let s = fluid(&sim)?;
    let q = s.flow_rate(0, 0) / (s.grid().ny as f64 * h);
    Ok((q, worst, s.time()))
}

/// Masked-wall channel vs boundary-wall channel at the same body force.
pub fn masked_walls(cells_across: usize, progress: &dyn Progress) -> Result<CaseResult> {
    let t0 = Instant::now();
    progress.update("masked-walls", 0.0);
    let (q_wall, d1, _) = body_force_channel(cells_across, false)?;
    progress.update("masked-walls", 0.5);
    let (q_mask, d2, _) = body_force_channel(cells_across, true)?;
    let wall = t0.elapsed().as_secs_f64();
    let case = "masked-walls";
    let worst = d1.max(d2);
    Ok(CaseResult {
        measurements: vec![
            Measurement::relative(
                case,
                "poiseuille_masked_over_boundary_wall_flow_rate",
                q_mask / q_wall,
                1.0,
                0.5,
            )
            .with_wall_s(wall),
            Measurement::absolute(case, "divergence_max_abs_h_over_U", worst, 0.0, 1e-8)
                .with_wall_s(wall),
        ],
        figures: vec![],
        wall_s: wall,
        max_divergence_normalised: worst,
        steps: 0,
    })
}

/// A channel with a staircase step (a solid block on the lower wall over a third of the
/// length, half the gap high), uniform inlet, outlet: the flow rate through every x plane
/// must agree to round-off (mass conservation with the mask).
pub fn staircase_mass(cells_across: usize, progress: &dyn Progress) -> Result<CaseResult> {
    let t0 = Instant::now();
    let a = 1e-3;
    let h = a / cells_across as f64;
    let nx = 3 * cells_across;
    // the scene staircase_mass.toml at 3N x 2 x N cells (its solid boxes in metres)
    let mut sim = build_case(STAIRCASE_MASS, |sc| {
        sc.domain.size = [3.0 * a, 2.0 * h, a];
        if let Some(f) = &mut sc.fluid {
            f.cell_size = h;
        }
    })?;
    let steps = 100;
    let mut worst: f64 = 0.0;
    for n in 0..steps {
        step_tracked(&mut sim, &mut worst)?;
        progress.update("staircase-mass", n as f64 / steps as f64);
    }
    let s = fluid(&sim)?;
    let q: Vec<f64> = (0..=nx).map(|i| s.flow_rate(0, i)).collect();
    let q_in = q[0];
    let imbalance = q.iter().map(|v| (v - q_in).abs()).fold(0.0, f64::max) / q_in.abs();
    let wall = t0.elapsed().as_secs_f64();
    let case = "staircase-mass";
    Ok(CaseResult {
        measurements: vec![
            Measurement::absolute(
                case,
                "divergence_plane_flow_rate_imbalance_abs_rel",
                imbalance,
                0.0,
                1e-8,
            )
            .with_wall_s(wall),
            Measurement::absolute(case, "divergence_max_abs_h_over_U", worst, 0.0, 1e-8)
                .with_wall_s(wall),
        ],
        figures: vec![],
        wall_s: wall,
        max_divergence_normalised: worst,
        steps: s.steps(),
    })
}

/// Taylor-Green vortex in a periodic box of side 2 pi (one cell thick in z):
/// u = sin x cos y e^(-2 nu t), v = -cos x sin y e^(-2 nu t), nu = 0.1 m^2/s, to t = 2.5 s.
/// Returns (relative L2 velocity error, KE(t)/KE(0), exp(-4 nu t), result).
pub fn taylor_green(
    cells_per_period: usize,
    progress: &dyn Progress,
) -> Result<(f64, f64, f64, CaseResult)> {
    let t0 = Instant::now();
    let n = cells_per_period;
    let h = 2.0 * PI / n as f64;
    let (nu, t_end) = (0.1, 2.5);
    // the scene taylor_green.toml at N x N x 1 cells (its initial velocity and pressure are
    // the exact field at t = 0), stepped by the driver as `proppant run` steps it: the
    // scene's automatic step, the last one shortened to end at t_end
    let mut sim = build_case(TAYLOR_GREEN, |sc| {
        sc.domain.size = [2.0 * PI, 2.0 * PI, h];
        if let Some(f) = &mut sc.fluid {
            f.cell_size = h;
        }
    })?;
    let exact = |d: usize, x: [f64; 3], t: f64| -> f64 {
        let decay = (-2.0 * nu * t).exp();
        match d {
            0 => x[0].sin() * x[1].cos() * decay,
            1 => -x[0].cos() * x[1].sin() * decay,
            _ => 0.0,
        }
    };
    let ke0 = fluid(&sim)?.kinetic_energy();
    let mut worst: f64 = 0.0;
    let mut ke_series = vec![(0.0, 1.0)];
    rayon::scope(|_| -> Result<()> {
        while running(&sim) {
            step_tracked(&mut sim, &mut worst)?;
            ke_series.push((sim.time(), fluid(&sim)?.kinetic_energy() / ke0));
            progress.update("taylor-green", sim.time() / t_end);
        }
        Ok(())
    })?;
    let s = fluid(&sim)?;
    let (mut num, mut den) = (0.0, 0.0);
    for d in 0..2 {
        let f = &s.velocity()[d];
        for c in f.interior_indices() {
            let l = f.logical(c);
            if l[d] == n as isize {
                continue; // periodic duplicate
            }
            let mut x = [0.0; 3];
            for a in 0..3 {
                x[a] = (l[a] as f64 + if a == d { 0.0 } else { 0.5 }) * h;
            }
            let e = exact(d, x, s.time());
            num += (f.data()[c] - e).powi(2);
            den += e * e;
        }
    }
    let l2 = (num / den).sqrt();
    let ke_ratio = s.kinetic_energy() / ke0;
    // KE of Taylor-Green decays as exp(-4 nu t)
    let ke_exact = (-4.0 * nu * s.time()).exp();
    let wall = t0.elapsed().as_secs_f64();
    let mut fig = Figure::new(
        "taylor-green-ke",
        &format!("Taylor-Green kinetic energy, {n} cells per period"),
        "t [s]",
        "KE / KE0",
    );
    fig.series
        .push(Series::new("proppant", ke_series, SeriesStyle::Line));
    fig.series.push(Series::new(
        "exp(-4 nu t)",
        (0..=50)
            .map(|k| {
                let t = t_end * k as f64 / 50.0;
                (t, (-4.0 * nu * t).exp())
            })
            .collect(),
        SeriesStyle::Dashed,
    ));
    Ok((
        l2,
        ke_ratio,
        ke_exact,
        CaseResult {
            measurements: vec![],
            figures: vec![fig],
            wall_s: wall,
            max_divergence_normalised: worst,
            steps: s.steps(),
        },
    ))
}

/// Ghia et al. (1982) centre-line data: (y, u) along x = 0.5 and (x, v) along y = 0.5.
/// (coordinate, velocity) pairs of one centre line.
pub type Profile = Vec<(f64, f64)>;

pub fn ghia_table(reynolds: u32) -> Result<(Profile, Profile)> {
    let (cu, cv) = match reynolds {
        100 => (1, 4),
        1000 => (2, 5),
        _ => {
            return Err(Error::invalid(
                "cavity Reynolds number",
                reynolds,
                "100 or 1000",
            ))
        }
    };
    let mut u = Vec::new();
    let mut v = Vec::new();
    for line in GHIA_CSV.lines() {
        if line.starts_with('#') || line.starts_with('y') || line.trim().is_empty() {
            continue;
        }
        let cols: Vec<f64> = line
            .split(',')
            .map(|t| t.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| Error::Io {
                path: "reference-data/ghia1982_cavity_centrelines.csv".into(),
                detail: e.to_string(),
            })?;
        u.push((cols[0], cols[cu]));
        v.push((cols[3], cols[cv]));
    }
    Ok((u, v))
}

/// Lid-driven cavity (unit square, lid u = 1 at y = 1, periodic slab in z) to steady state.
/// Returns (max |u - u_Ghia|, max |v - v_Ghia|) over the interior table points, in % of the
/// lid speed, plus the profiles figure.
pub fn cavity(
    reynolds: u32,
    cells: usize,
    progress: &dyn Progress,
) -> Result<(f64, f64, CaseResult)> {
    let t0 = Instant::now();
    let (u_ref, v_ref) = ghia_table(reynolds)?;
    let h = 1.0 / cells as f64;
    // the scene cavity_re{100,1000}.toml at N x N x 1 cells (lid: a moving no-slip face;
    // multigrid pressure)
    let file = if reynolds >= 1000 {
        CAVITY_RE1000
    } else {
        CAVITY_RE100
    };
    let mut sim = build_case(file, |sc| {
        sc.domain.size = [1.0, 1.0, h];
        if let Some(f) = &mut sc.fluid {
            f.cell_size = h;
        }
    })?;
    // steady when the velocity changes by < 1e-6 (of the lid speed) per unit time, or at
    // the scene's end time
    let t_max = sim.scene().time.end;
    let mut worst: f64 = 0.0;
    let mut snapshot = fluid(&sim)?.velocity().clone();
    let mut next_check = 1.0;
    loop {
        step_tracked(&mut sim, &mut worst)?;
        let s = fluid(&sim)?;
        if s.time() >= next_check {
            let mut change: f64 = 0.0;
            for (now, before) in s.velocity().iter().zip(&snapshot).take(2) {
                for (a, b) in now.data().iter().zip(before.data()) {
                    change = change.max((a - b).abs());
                }
            }
            snapshot = s.velocity().clone();
            next_check += 1.0;
            if change < 1e-6 || s.time() >= t_max {
                break;
            }
        }
        progress.update(&format!("cavity-re{reynolds}"), s.time() / t_max);
    }
    let s = fluid(&sim)?;
    let z = 0.5 * h;
    let mut eu: f64 = 0.0;
    let mut ev: f64 = 0.0;
    let mut sim_u = Vec::new();
    let mut sim_v = Vec::new();
    for &(y, u) in &u_ref {
        if y <= 0.0 || y >= 1.0 {
            continue;
        }
        let us = s.velocity_at([0.5, y, z])[0];
        eu = eu.max((us - u).abs());
    }
    for &(x, v) in &v_ref {
        if x <= 0.0 || x >= 1.0 {
            continue;
        }
        let vs = s.velocity_at([x, 0.5, z])[1];
        ev = ev.max((vs - v).abs());
    }
    for k in 0..=100 {
        let t = k as f64 / 100.0;
        sim_u.push((s.velocity_at([0.5, t, z])[0], t));
        sim_v.push((t, s.velocity_at([t, 0.5, z])[1]));
    }
    let mut fig = Figure::new(
        &format!("cavity-re{reynolds}-centrelines"),
        &format!("Lid-driven cavity Re {reynolds}, {cells}^2 cells: u(x=0.5, y) and v(x, y=0.5)"),
        "u (vs y) / position x (for v)",
        "y (for u) / v",
    );
    fig.series
        .push(Series::new("u(y) proppant", sim_u, SeriesStyle::Line));
    fig.series.push(Series::new(
        "u(y) Ghia 1982",
        u_ref.iter().map(|&(y, u)| (u, y)).collect(),
        SeriesStyle::Markers,
    ));
    fig.series
        .push(Series::new("v(x) proppant", sim_v, SeriesStyle::Line));
    fig.series.push(Series::new(
        "v(x) Ghia 1982",
        v_ref.clone(),
        SeriesStyle::Markers,
    ));
    let wall = t0.elapsed().as_secs_f64();
    Ok((
        100.0 * eu,
        100.0 * ev,
        CaseResult {
            measurements: vec![],
            figures: vec![fig],
            wall_s: wall,
            max_divergence_normalised: worst,
            steps: s.steps(),
        },
    ))
}

/// Cells per characteristic length of each case, per tier.
fn case_resolutions(tier: Tier) -> Vec<(&'static str, Vec<usize>)> {
    match tier {
        Tier::Quick => vec![
            ("poiseuille-periodic", vec![10, 20, 40]),
            ("poiseuille-inlet-outlet", vec![10, 20, 40]),
            ("masked-walls", vec![10, 20, 40]),
            ("staircase-mass", vec![10, 20, 40]),
            ("taylor-green", vec![16, 32, 64]),
            ("cavity-re100", vec![16, 24, 32]),
            ("cavity-re1000", vec![16, 24, 32, 64]),
        ],
        Tier::Full => vec![
            ("poiseuille-periodic", vec![10, 20, 40, 80]),
            ("poiseuille-inlet-outlet", vec![10, 20, 40]),
            ("masked-walls", vec![10, 20, 40, 80]),
            ("staircase-mass", vec![10, 20, 40]),
            ("taylor-green", vec![16, 32, 64, 128]),
            ("cavity-re100", vec![32, 64, 128]),
            ("cavity-re1000", vec![64, 128]),
        ],
    }
}

/// Gate of the cavity rows: the 2 % bar applies from this many cells on (Ghia used 129^2):
/// every Re 100 resolution; Re 1000 from 64 cells, its coarser rows gated through the
/// observed order from 32 to 64 cells ([`CAVITY_ORDER_FROM`]).
fn cavity_gate_from(reynolds: u32) -> usize {
    if reynolds >= 1000 {
        64
    } else {
        16
    }
}

/// The Re 1000 cavity's observed-order row is made at this many cells (against half of it;
/// below 32 cells the Re 1000 error is not yet in its asymptotic range: 16 -> 32 gives ~1).
const CAVITY_ORDER_FROM: usize = 64;

/// Rows of earlier runs (case, cells) -> measurements, for observed orders.
static RUN_CACHE: Mutex<Vec<(String, usize, Vec<Measurement>)>> = Mutex::new(Vec::new());

fn cached_rows(case: &str, cells: usize) -> Option<Vec<Measurement>> {
    let cache = RUN_CACHE.lock().unwrap_or_else(|e| e.into_inner());
    cache
        .iter()
        .find(|(c, n, _)| c == case && *n == cells)
        .map(|t| t.2.clone())
}

fn store_rows(case: &str, cells: usize, rows: &[Measurement]) {
    let mut cache = RUN_CACHE.lock().unwrap_or_else(|e| e.into_inner());
    cache.retain(|(c, n, _)| !(c == case && *n == cells));
    cache.push((case.to_string(), cells, rows.to_vec()));
}

/// The error of row `metric` (its `error_pct`: the relative error in %, or the value of an
/// `abs` row against 0, e.g. an L2 error).
fn error_of(rows: &[Measurement], metric: &str) -> f64 {
    rows.iter()
        .find(|m| m.metric == metric)
        .map_or(f64::NAN, |m| m.error_pct)
}

/// Observed-order rows of one convergence study: for each (metric, order metric), the order
/// log2(e(cells/2) / e(cells)) against the formal order 2, gated within 10 % of it. The
/// coarse run is taken from the cache, or run by `coarse` if absent.
fn order_rows(
    case: &str,
    cells: usize,
    fine: &[Measurement],
    pairs: &[(&str, &str)],
    wall_s: f64,
    coarse: impl FnOnce() -> Result<Vec<Measurement>>,
) -> Result<Vec<Measurement>> {
    let coarse_rows = match cached_rows(case, cells / 2) {
        Some(rows) => rows,
        None => coarse()?,
    };
    Ok(pairs
        .iter()
        .map(|(metric, order_metric)| {
            // observed order p = log(e_2h / e_h) / log 2 (Roache 1998, eq 5.4.1 with r = 2)
            let order = (error_of(&coarse_rows, metric) / error_of(fine, metric)).ln() / 2f64.ln();
            Measurement::relative(case, *order_metric, order, FORMAL_ORDER, ORDER_BAND_PCT)
                .with_wall_s(wall_s)
        })
        .collect())
}

/// Formal order of the solver's space-time discretisation (MAC central differences, AB2 /
/// Crank-Nicolson): every observed order is gated against it.
const FORMAL_ORDER: f64 = 2.0;
/// Band of the observed orders around [`FORMAL_ORDER`] [%].
const ORDER_BAND_PCT: f64 = 10.0;

/// The studies of a Poiseuille case: the L2 error (existing row), the centre line and the
/// pressure gradient (issue 17: their coarse rows are gated through these orders).
fn poiseuille_order_pairs(gradient_metric: &'static str) -> [(&'static str, &'static str); 3] {
    [
        (
            "poiseuille_l2_error_rel_abs",
            "poiseuille_l2_observed_order",
        ),
        (
            "poiseuille_centreline_velocity_over_u_mean",
            "poiseuille_centreline_observed_order",
        ),
        (
            gradient_metric,
            "poiseuille_pressure_gradient_observed_order",
        ),
    ]
}

const PERIODIC_GRADIENT: &str = "poiseuille_forcing_pressure_gradient_over_12_nu_U_per_a2";
const INLET_GRADIENT: &str = "poiseuille_dpdx_over_12_mu_U_per_a2";

/// The rows of one cavity run (max centre-line errors in % of the lid speed, divergence).
fn cavity_rows(
    re: u32,
    cells: usize,
    eu: f64,
    ev: f64,
    divergence: f64,
    w: f64,
) -> Vec<Measurement> {
    let case = format!("cavity-re{re}");
    let gate = if cells >= cavity_gate_from(re) {
        2.0
    } else {
        f64::INFINITY
    };
    vec![
        Measurement::absolute(
            &case,
            format!("cavity_re{re}_u_vertical_centreline_max_abs_err_pct_of_lid"),
            eu,
            0.0,
            gate,
        )
        .with_wall_s(w),
        Measurement::absolute(
            &case,
            format!("cavity_re{re}_v_horizontal_centreline_max_abs_err_pct_of_lid"),
            ev,
            0.0,
            gate,
        )
        .with_wall_s(w),
        Measurement::absolute(&case, "divergence_max_abs_h_over_U", divergence, 0.0, 1e-8)
            .with_wall_s(w),
    ]
}

/// The Taylor-Green rows of one run (without the divergence row).
fn taylor_green_rows(l2: f64, ke: f64, ke_exact: f64, cells: usize, w: f64) -> Vec<Measurement> {
    let case = "taylor-green";
    let gate = if cells >= 64 { 1.0 } else { f64::INFINITY };
    vec![
        Measurement::absolute(
            case,
            "taylor-green_l2_velocity_error_rel_abs",
            l2,
            0.0,
            f64::INFINITY,
        )
        .with_wall_s(w),
        Measurement::relative(
            case,
            "taylor-green_kinetic_energy_ratio_at_t",
            ke,
            ke_exact,
            gate,
        )
        .with_wall_s(w),
    ]
}

pub struct FluidVerification;

impl Benchmark for FluidVerification {
    fn name(&self) -> &'static str {
        "fluid-verification"
    }
    fn seed_section(&self) -> &'static str {
        "3.1.2, eqs 3.7-3.9"
    }
    fn description(&self) -> &'static str {
        "The incompressible Navier-Stokes solver (MAC grid, fractional-step projection, AB2 advection, \
         explicit/Crank-Nicolson viscous term, FFT or multigrid-PCG pressure) against exact solutions: plane \
         Poiseuille (periodic with mean-velocity forcing, and uniform inlet / zero-gradient outlet; centre line \
         1.5 u_mean, second-order L2 error), the 2-D Taylor-Green vortex (second-order velocity error, kinetic \
         energy exp(-4 nu t)); the lid-driven cavity at Re 100 and 1000 against Ghia, Ghia & Shin (1982) \
         (max |u - u_Ghia| and |v - v_Ghia| over the table points, in % of the lid speed); a channel whose walls \
         are solid-mask cells against the boundary-wall channel at the same body force; mass conservation past \
         a staircase step; and max |div u| h / U after every projection. Resolution = cells across the gap, \
         the period or the cavity side."
    }
    fn references(&self) -> Vec<Reference> {
        vec![
            Reference::new(
                "Plane Poiseuille flow",
                "exact: u = 6 U s (1 - s), centre 1.5 U, dp/dx = 12 mu U / a^2",
            ),
            Reference::new(
                "Taylor-Green vortex (2-D)",
                "exact: u = sin x cos y e^(-2 nu t), v = -cos x sin y e^(-2 nu t); KE ~ e^(-4 nu t)",
            ),
            Reference::new(
                "Ghia, Ghia & Shin (1982) Tables I-II",
                "reference-data/ghia1982_cavity_centrelines.csv (printed table, transcription of barbagroup/cuIBM)",
            ),
        ]
    }
    fn resolutions(&self, tier: Tier) -> Vec<Resolution> {
        let mut all: Vec<usize> = case_resolutions(tier)
            .into_iter()
            .flat_map(|(_, r)| r)
            .collect();
        all.sort_unstable();
        all.dedup();
        all.into_iter()
            .map(|n| Resolution::new(n.to_string(), 1.0 / n as f64))
            .collect()
    }
    fn run(
        &self,
        tier: Tier,
        resolution: &Resolution,
        progress: &dyn Progress,
    ) -> Result<RunOutput> {
        let cells: usize = resolution
            .label
            .parse()
            .map_err(|_| Error::invalid("resolution", &resolution.label, "a cell count"))?;
        let mut out = RunOutput::default();
        let cases = case_resolutions(tier);
        let wants = |case: &str| cases.iter().any(|(c, r)| *c == case && r.contains(&cells));
        for (case, gradient) in [
            ("poiseuille-periodic", PERIODIC_GRADIENT),
            ("poiseuille-inlet-outlet", INLET_GRADIENT),
        ] {
            if !wants(case) {
                continue;
            }
            let run_case = |n: usize| -> Result<CaseResult> {
                if case == "poiseuille-periodic" {
                    poiseuille_periodic(n, progress)
                } else {
                    poiseuille_inlet_outlet(n, progress)
                }
            };
            let r = run_case(cells)?;
            store_rows(case, cells, &r.measurements);
            if cells >= 20 {
                let orders = order_rows(
                    case,
                    cells,
                    &r.measurements,
                    &poiseuille_order_pairs(gradient),
                    r.wall_s,
                    || Ok(run_case(cells / 2)?.measurements),
                )?;
                out.measurements.extend(r.measurements);
                out.measurements.extend(orders);
            } else {
                out.measurements.extend(r.measurements);
            }
            out.stage_seconds.push((case.into(), r.wall_s));
        }
        if wants("masked-walls") {
            let r = masked_walls(cells, progress)?;
            out.measurements.extend(r.measurements);
            out.stage_seconds.push(("masked-walls".into(), r.wall_s));
        }
        if wants("staircase-mass") {
            let r = staircase_mass(cells, progress)?;
            out.measurements.extend(r.measurements);
            out.stage_seconds.push(("staircase-mass".into(), r.wall_s));
        }
        if wants("taylor-green") {
            let case = "taylor-green";
            let (l2, ke, ke_exact, r) = taylor_green(cells, progress)?;
            let w = r.wall_s;
            let rows = taylor_green_rows(l2, ke, ke_exact, cells, w);
            store_rows(case, cells, &rows);
            out.measurements.extend(rows.iter().cloned());
            if cells >= 32 {
                out.measurements.extend(order_rows(
                    case,
                    cells,
                    &rows,
                    &[
                        (
                            "taylor-green_l2_velocity_error_rel_abs",
                            "taylor-green_l2_observed_order",
                        ),
                        (
                            "taylor-green_kinetic_energy_ratio_at_t",
                            "taylor-green_kinetic_energy_observed_order",
                        ),
                    ],
                    w,
                    || {
                        let (l2, ke, ke_exact, r) = taylor_green(cells / 2, progress)?;
                        Ok(taylor_green_rows(l2, ke, ke_exact, cells / 2, r.wall_s))
                    },
                )?);
            }
            out.measurements.push(
                Measurement::absolute(
                    case,
                    "divergence_max_abs_h_over_U",
                    r.max_divergence_normalised,
                    0.0,
                    1e-8,
                )
                .with_wall_s(w),
            );
            out.figures.extend(r.figures);
            out.stage_seconds.push((case.into(), w));
        }
        for re in [100u32, 1000] {
            let case = format!("cavity-re{re}");
            if !wants(&case) {
                continue;
            }
            let (eu, ev, r) = cavity(re, cells, progress)?;
            let w = r.wall_s;
            let rows = cavity_rows(re, cells, eu, ev, r.max_divergence_normalised, w);
            store_rows(&case, cells, &rows);
            out.measurements.extend(rows.iter().cloned());
            if re >= 1000 && cells == CAVITY_ORDER_FROM {
                out.measurements.extend(order_rows(
                    &case,
                    cells,
                    &rows,
                    &[
                        (
                            "cavity_re1000_u_vertical_centreline_max_abs_err_pct_of_lid",
                            "cavity_re1000_u_observed_order",
                        ),
                        (
                            "cavity_re1000_v_horizontal_centreline_max_abs_err_pct_of_lid",
                            "cavity_re1000_v_observed_order",
                        ),
                    ],
                    w,
                    || {
                        let (eu, ev, r) = cavity(re, cells / 2, progress)?;
                        Ok(cavity_rows(
                            re,
                            cells / 2,
                            eu,
                            ev,
                            r.max_divergence_normalised,
                            r.wall_s,
                        ))
                    },
                )?);
            }
            out.figures.extend(r.figures);
            out.stage_seconds.push((case.clone(), w));
        }
        out.notes.push(
            "Centre-line velocities of the channels are the quadratic through the three cell-centre samples \
             nearest the centre (the discrete Poiseuille profile is a parabola shifted by G h^2 / (8 nu)); \
             the centre-line bar (0.5 %) is gated from 20 cells across; the 10-cell rows of the centre line, \
             the L2 error and the pressure gradient are gated through their observed orders (within 10 % of 2)."
                .to_string(),
        );
        out.notes.push(format!(
            "Cavity rows are gated at 2 % of the lid speed from {} cells (Re 100) and {} cells (Re 1000) on; \
             the coarser Re 1000 rows are gated through the observed order of the max error from 32 to 64 cells \
             (within 10 % of 2; from 16 cells the error is not yet asymptotic). No order is taken above 64 cells: \
             the reference is Ghia's own 129^2 solution, so from 64 to 128 cells the error meets the reference's \
             (the full-tier run of b1ad1b2 read orders 2.57 (u) and 0.69 (v) there, and 1.45 / -0.63 from 80 to 160).",
            cavity_gate_from(100),
            cavity_gate_from(1000)
        ));
        Ok(out)
    }

    fn summary_figures(&self, rows: &[Row]) -> Vec<Figure> {
        let mut fig = Figure::new(
            "convergence",
            "Velocity L2 error against cells across (second order: slope -2)",
            "cells across",
            "relative L2 error",
        )
        .log_log();
        for (case, metric) in [
            ("poiseuille-periodic", "poiseuille_l2_error_rel_abs"),
            ("poiseuille-inlet-outlet", "poiseuille_l2_error_rel_abs"),
            ("taylor-green", "taylor-green_l2_velocity_error_rel_abs"),
        ] {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.case == case && r.metric == metric)
                .filter_map(|r| r.resolution.parse::<f64>().ok().map(|n| (n, r.value)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if let Some(&(n0, e0)) = pts.first() {
                let slope: Vec<(f64, f64)> = pts
                    .iter()
                    .map(|&(n, _)| (n, e0 * (n0 / n).powi(2)))
                    .collect();
                fig.series.push(Series::new(
                    format!("{case} (2nd order from the first point)"),
                    slope,
                    SeriesStyle::Dashed,
                ));
            }
            fig.series
                .push(Series::new(case, pts, SeriesStyle::LineMarkers));
        }
        vec![fig]
    }
}
