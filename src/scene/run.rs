//! `proppant run`: step a built [`Simulation`] to the scene's end time, writing
//! VTK files every `output.every` steps, `series.csv` of global quantities,
//! `run.toml` (the resolved scene) and checkpoints.

use super::build::build;
use super::Scene;
use crate::io::checkpoint;
use crate::io::series::TimeSeries;
use crate::io::vtk::{self, DataArray};
use crate::simulation::{Simulation, StageTime};
use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Command-line options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory (created if needed).
    pub out: PathBuf,
    /// Continue from this checkpoint instead of the initial state.
    pub restart: Option<PathBuf>,
}

/// What the progress callback sees.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// Simulated time [s].
    pub time: f64,
    /// Scene end time [s].
    pub end: f64,
    /// Steps taken (from the start of the simulation, restarts included).
    pub steps: u64,
    /// Steps per wall-clock second in this invocation.
    pub steps_per_second: f64,
    /// Estimated wall seconds to the end (None until measurable).
    pub eta_seconds: Option<f64>,
    /// The last report of the run.
    pub finished: bool,
}

/// The result of a finished run.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub steps: u64,
    pub time: f64,
    pub wall_seconds: f64,
    pub vtk_files: Vec<PathBuf>,
    pub checkpoint: PathBuf,
    /// Wall seconds per stage of the step over this run (also in `stages.csv`).
    pub stages: Vec<StageTime>,
    /// Neighbour-list builds of the DEM over the run (None without particles).
    pub neighbour_builds: Option<u64>,
    /// Spatial sorts (renumberings) of the particles over the run (None without particles).
    pub spatial_sorts: Option<u64>,
    /// Guard checks inside a coupled CFD step that found the auto DEM step above the
    /// limit but within `dem::COUPLED_OVERSHOOT_LIMIT` of it, and the worst step / limit
    /// (None without particles).
    pub guard_overshoots: Option<(u64, f64)>,
    /// Guard checks that found a fixed DEM step above the contact-damping bound, and the
    /// worst step / bound (None without particles).
    pub damping_exceedances: Option<(u64, f64)>,
}

/// Columns of `series.csv` common to every scene.
const BASE_COLUMNS: [&str; 3] = ["time_s", "step", "dt_s"];
/// Columns of the particles (when the scene has them).
/// (`pair_contacts`: particle pairs touching at the last force evaluation; the mean
/// position is the centroid of the centres, e.g. half a settled bed's height.)
const DEM_COLUMNS: [&str; 11] = [
    "particle_count",
    "removed_count",
    "kinetic_energy_J",
    "mean_velocity_x_m_s",
    "mean_velocity_y_m_s",
    "mean_velocity_z_m_s",
    "particle_steps",
    "pair_contacts",
    "mean_position_x_m",
    "mean_position_y_m",
    "mean_position_z_m",
];
/// Columns of the fluid (when the scene has one): kinetic energy, the flow rate
/// through the x = x_min face plane, the bulk velocity along the forcing axis (x
/// without forcing), the pressure drop along x including the forcing equivalent
/// rho (G + g_x) L_x, and the largest velocity divergence.
const FLUID_COLUMNS: [&str; 5] = [
    "fluid_kinetic_energy_J",
    "flow_rate_x_m3_s",
    "bulk_velocity_m_s",
    "pressure_drop_x_Pa",
    "max_divergence_1_s",
];

fn columns(sim: &Simulation) -> Vec<&'static str> {
    let mut c: Vec<&str> = BASE_COLUMNS.to_vec();
    if sim.dem().is_some() {
        c.extend(DEM_COLUMNS);
    }
    if sim.fluid().is_some() {
        c.extend(FLUID_COLUMNS);
    }
    c
}

/// Output writers of one run.
struct Outputs {
    dir: PathBuf,
    series: Option<TimeSeries>,
    particles_pvd: Vec<(f64, String)>,
    fluid_pvd: Vec<(f64, String)>,
    vtk: bool,
    written: Vec<PathBuf>,
    /// Step of the last output (restart: the checkpoint's step, already written).
    last_step: Option<u64>,
}

impl Outputs {
    fn open(dir: &Path, sim: &Simulation, restart_at: Option<f64>) -> Result<Self> {
        let scene = sim.scene();
        let header = columns(sim);
        let series = if scene.output.csv {
            let path = dir.join("series.csv");
            Some(match restart_at {
                None => TimeSeries::create(&path, &header)?,
                Some(t) => TimeSeries::resume(&path, &header, t)?,
            })
        } else {
            None
        };
        let previous = |name: &str| match restart_at {
            None => Vec::new(),
            Some(t) => read_pvd(&dir.join(name))
                .into_iter()
                .filter(|(time, _)| *time <= t)
                .collect(),
        };
        Ok(Self {
            dir: dir.to_path_buf(),
            series,
            particles_pvd: previous("particles.pvd"),
            fluid_pvd: previous("fluid.pvd"),
            vtk: scene.output.vtk,
            written: Vec::new(),
            last_step: restart_at.map(|_| sim.steps()),
        })
    }

    /// One output: a CSV row and (if enabled) a particle `.vtp` and a fluid `.vti`,
    /// each listed in its `.pvd` collection.
    fn write(&mut self, sim: &Simulation) -> Result<()> {
        let time = sim.time();
        let step = sim.steps();
        self.last_step = Some(step);
        if let Some(series) = &mut self.series {
            let mut row = vec![time, step as f64, sim.dt()];
            if let Some(dem) = sim.dem() {
                let p = dem.particles();
                let n = p.len().max(1) as f64;
                let mut mean = [0.0; 3];
                let mut centroid = [0.0; 3];
                for (v, x) in p.velocity.iter().zip(&p.position) {
                    for a in 0..3 {
                        mean[a] += v[a] / n;
                        centroid[a] += x[a] / n;
                    }
                }
                row.extend([
                    p.len() as f64,
                    dem.removed_count() as f64,
                    dem.kinetic_energy(),
                    mean[0],
                    mean[1],
                    mean[2],
                    dem.step_count() as f64,
                    dem.pair_contact_count() as f64,
                    centroid[0],
                    centroid[1],
                    centroid[2],
                ]);
            }
            if let Some(f) = sim.fluid() {
                let axis = f.forcing_axis().unwrap_or(0);
                row.extend([
                    f.kinetic_energy(),
                    f.flow_rate(0, 0),
                    f.bulk_velocity(axis),
                    f.pressure_drop_x(),
                    f.max_divergence(),
                ]);
            }
            series.push(&row)?;
            series.flush()?;
        }
        if !self.vtk {
            return Ok(());
        }
        if let Some(dem) = sim.dem() {
            let p = dem.particles();
            let name = format!("particles_{step:09}.vtp");
            let path = self.dir.join(&name);
            let ids: Vec<f64> = p.id.iter().map(|&i| i as f64).collect();
            vtk::write_particles_vtp(
                &path,
                &p.position,
                &[
                    DataArray::Vector("velocity", &p.velocity),
                    DataArray::Vector("angular_velocity", &p.angular_velocity),
                    DataArray::Vector("force", &p.force),
                    DataArray::Scalar("radius", &p.radius),
                    DataArray::Scalar("id", &ids),
                ],
            )?;
            self.particles_pvd.retain(|(_, f)| *f != name);
            self.particles_pvd.push((time, name));
            vtk::write_pvd(&self.dir.join("particles.pvd"), &self.particles_pvd)?;
            self.written.push(path);
        }
        if let Some(f) = sim.fluid() {
            let g = *f.grid();
            let cells = g.cells();
            let velocity: Vec<[f64; 3]> = (0..cells).map(|c| f.cell_velocity(c)).collect();
            let solid: Vec<f64> = f.solid().iter().map(|&s| s as u8 as f64).collect();
            let name = format!("fluid_{step:09}.vti");
            let path = self.dir.join(&name);
            vtk::write_grid_vti(
                &path,
                [g.nx, g.ny, g.nz],
                g.h,
                g.origin,
                &[
                    DataArray::Vector("velocity", &velocity),
                    DataArray::Scalar("pressure", f.pressure()),
                    DataArray::Scalar("void_fraction", f.void_fraction()),
                    DataArray::Scalar("solid", &solid),
                ],
            )?;
            self.fluid_pvd.retain(|(_, file)| *file != name);
            self.fluid_pvd.push((time, name));
            vtk::write_pvd(&self.dir.join("fluid.pvd"), &self.fluid_pvd)?;
            self.written.push(path);
        }
        Ok(())
    }
}

/// (time, file) entries of an existing `.pvd` written by [`vtk::write_pvd`].
fn read_pvd(path: &Path) -> Vec<(f64, String)> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let attr = |line: &str, key: &str| -> Option<String> {
        let k = format!("{key}=\"");
        let s = line.find(&k)? + k.len();
        let e = line[s..].find('"')? + s;
        Some(line[s..e].to_string())
    };
    text.lines()
        .filter(|l| l.contains("<DataSet"))
        .filter_map(|l| {
            let t = attr(l, "timestep")?.parse().ok()?;
            Some((t, attr(l, "file")?))
        })
        .collect()
}

/// Most steps `run_scene` takes between two looks at outputs and progress.
const STEPS_PER_CALL: u64 = 64;

/// Load, build (or restore) and run `scene_path`, calling `progress` about five
/// times a wall second.
pub fn run_scene(
    scene_path: &Path,
    options: &RunOptions,
    progress: &mut (dyn FnMut(&Progress) + Send),
) -> Result<RunSummary> {
    let scene = Scene::load(scene_path)?;
    let mut sim = match &options.restart {
        None => build(&scene, scene_path)?,
        Some(ck) => {
            let bytes = checkpoint::read_file(ck)?;
            Simulation::restore_with(
                &bytes,
                &ck.display().to_string(),
                Some((&scene, scene_path)),
            )?
        }
    };
    let restart_at = options.restart.as_ref().map(|_| sim.time());
    std::fs::create_dir_all(&options.out).map_err(|e| Error::Io {
        path: options.out.display().to_string(),
        detail: e.to_string(),
    })?;
    std::fs::write(options.out.join("run.toml"), scene.to_toml()?).map_err(|e| Error::Io {
        path: options.out.join("run.toml").display().to_string(),
        detail: e.to_string(),
    })?;
    let mut outputs = Outputs::open(&options.out, &sim, restart_at)?;
    if restart_at.is_none() {
        outputs.write(&sim)?;
    }
    let end = scene.time.end;
    let every = scene.output.every as u64;
    let checkpoint_every = scene.output.checkpoint_every as u64;
    let started = Instant::now();
    let first = (sim.steps(), sim.time());
    let mut last_report = started;
    // The loop runs inside the thread pool, so the solvers' parallel stages start from a
    // pool thread: stepping from outside it hands every step to the pool and back (a thread
    // switch, about 40 us, per DEM step).
    let stepped: Result<f64> = rayon::scope(|_| {
        let mut step_seconds = 0.0;
        // step until the end time is reached (to a millionth of a step of round-off)
        while sim.time() < end - 1e-6 * sim.dt() {
            let before = sim.steps();
            // as many steps at once as reach neither the next output nor checkpoint nor the
            // end (a DEM-only scene fuses them), at most STEPS_PER_CALL for the progress
            let next = |n: u64| if n > 0 { n - before % n } else { u64::MAX };
            let most = STEPS_PER_CALL.min(next(every)).min(next(checkpoint_every));
            let n = sim.steps_before(end, most).max(1);
            let step_start = Instant::now();
            sim.advance(n)?;
            step_seconds += step_start.elapsed().as_secs_f64();
            let steps = sim.steps();
            // a coupled step advances `interval` DEM steps: act when a multiple was crossed
            let crossed = |n: u64| n > 0 && steps / n > before / n;
            if crossed(every) {
                outputs.write(&sim)?;
            }
            if checkpoint_every > 0 && crossed(checkpoint_every) {
                let path = options.out.join(format!("checkpoint_{steps:09}.bin"));
                checkpoint::write_file(&path, &sim.checkpoint()?)?;
            }
            let now = Instant::now();
            if now.duration_since(last_report).as_secs_f64() >= 0.2 {
                last_report = now;
                progress(&progress_of(&sim, end, started, first));
            }
        }
        Ok(step_seconds)
    });
    let step_seconds = stepped?;
    if outputs.last_step != Some(sim.steps()) {
        outputs.write(&sim)?;
    }
    let checkpoint_path = options.out.join("checkpoint.bin");
    checkpoint::write_file(&checkpoint_path, &sim.checkpoint()?)?;
    let mut stages = sim.stage_times();
    let in_stages: f64 = stages.iter().map(|s| s.seconds).sum();
    stages.push(StageTime {
        name: "step overhead (outside the stages)",
        seconds: (step_seconds - in_stages).max(0.0),
    });
    stages.push(StageTime {
        name: "output, checkpoints and progress",
        seconds: (started.elapsed().as_secs_f64() - step_seconds).max(0.0),
    });
    write_stages(&options.out.join("stages.csv"), &stages)?;
    progress(&Progress {
        finished: true,
        eta_seconds: Some(0.0),
        ..progress_of(&sim, end, started, first)
    });
    Ok(RunSummary {
        steps: sim.steps(),
        time: sim.time(),
        wall_seconds: started.elapsed().as_secs_f64(),
        vtk_files: outputs.written,
        checkpoint: checkpoint_path,
        stages,
        neighbour_builds: sim.dem().map(|d| d.neighbor_list().builds),
        spatial_sorts: sim.dem().map(|d| d.sorts()),
        guard_overshoots: sim.dem().map(|d| d.guard_overshoots()),
        damping_exceedances: sim.dem().map(|d| d.damping_exceedances()),
    })
}

/// `stages.csv`: one row per stage of the step, its wall seconds and share of their sum.
fn write_stages(path: &Path, stages: &[StageTime]) -> Result<()> {
    let total: f64 = stages.iter().map(|s| s.seconds).sum();
    let mut text = String::from("stage,wall_s,share\n");
    for s in stages {
        let share = if total > 0.0 { s.seconds / total } else { 0.0 };
        text.push_str(&format!("{},{:.6},{:.4}\n", s.name, s.seconds, share));
    }
    std::fs::write(path, text).map_err(|e| Error::Io {
        path: path.display().to_string(),
        detail: e.to_string(),
    })
}

fn progress_of(
    sim: &Simulation,
    end: f64,
    started: Instant,
    (first_step, first_time): (u64, f64),
) -> Progress {
    let wall = started.elapsed().as_secs_f64();
    let steps_done = sim.steps() - first_step;
    let steps_per_second = if wall > 0.0 {
        steps_done as f64 / wall
    } else {
        0.0
    };
    let simulated = sim.time();
    let eta_seconds = if steps_done > 0 && wall > 0.0 && simulated > first_time {
        let rate = (simulated - first_time).max(f64::MIN_POSITIVE) / wall;
        Some(((end - simulated).max(0.0) / rate).min(1e9))
    } else {
        None
    };
    Progress {
        time: simulated,
        end,
        steps: sim.steps(),
        steps_per_second,
        eta_seconds,
        finished: false,
    }
}
