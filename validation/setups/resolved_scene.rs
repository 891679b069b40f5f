//! Resolved (immersed-boundary) benchmarks as scenes: read a benchmark's scene file
//! (`validation/benchmarks/<name>/<file>.toml`), vary the parameters the benchmark varies
//! (box, cell size, spacing, step) on the parsed [`Scene`], build it through
//! [`proppant::scene::build`] and step the [`Simulation`] driver as `proppant run` does.
//! The steady-state stop ([`run_to_steady`]) is an observer of the driver's steps: it
//! reads the per-particle forces the coupling reports (`Simulation::ib().diagnostics`) and
//! never touches the solvers. Used by `ib-drag-verification`, `wall-settling` and
//! `wake-drag`.

use proppant::scene::schema::{Coupling, FluidBoundary, InletProfile, ParticleBoundary, TimeStep};
use proppant::scene::{build, Scene, Simulation};
use proppant::{Error, Result};
use std::path::{Path, PathBuf};

/// The path of a benchmark's scene file: `validation/benchmarks/<folder>/<file>`.
pub fn scene_path(folder: &str, file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("benchmarks")
        .join(folder)
        .join(file)
}

/// Read and validate a benchmark's scene file (as `proppant check` does).
pub fn load(folder: &str, file: &str) -> Result<(Scene, PathBuf)> {
    let path = scene_path(folder, file);
    Ok((Scene::load(&path)?, path))
}

/// Build a scene varied from its file: it is written out as TOML and read back first, so
/// the varied scene passes the same parsing and validation as a file given to
/// `proppant run` (floats round-trip exactly), then [`build`] makes the driver.
pub fn build_varied(scene: &Scene, path: &Path) -> Result<Simulation> {
    let text = scene.to_toml()?;
    let name = format!("{} (varied by the benchmark)", path.display());
    let checked = Scene::from_toml_str(&text, &name)?;
    build(&checked, path)
}

/// Set the CFD step of a resolved scene to `dt` [s]: one DEM step per CFD step
/// (`coupling.interval = 1`, `time.dem_dt = dt`), so the driver's CFD step
/// `interval x dem_dt` is `dt` exactly.
pub fn set_cfd_step(scene: &mut Scene, dt: f64) -> Result<()> {
    match &mut scene.coupling {
        Coupling::Resolved { interval, .. } => *interval = 1,
        _ => {
            return Err(Error::invalid(
                "coupling.type",
                "not \"resolved\"",
                "\"resolved\" (a CFD step set through the DEM step)",
            ))
        }
    }
    scene.time.dem_dt = TimeStep::Fixed(dt);
    Ok(())
}

/// When [`run_to_steady`] stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyStop {
    /// Steps between two convergence checks.
    pub window: usize,
    /// Steady when the largest force component changed by less than this fraction of the
    /// largest force magnitude over one window ...
    pub tolerance: f64,
    /// ... after at least this many steps.
    pub min_steps: usize,
    /// Stop unconverged after this many steps.
    pub max_steps: usize,
}

/// The forces at the end of a run and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyRun {
    /// Hydrodynamic force per particle at the last step [N] (`ib().diagnostics[i].force`).
    pub forces: Vec<[f64; 3]>,
    pub steps: usize,
    pub converged: bool,
    /// Relative force change over the last window.
    pub last_change: f64,
}

/// The hydrodynamic forces the coupling reported at the last step.
pub fn forces(sim: &Simulation) -> Result<Vec<[f64; 3]>> {
    let ib = sim.ib().ok_or_else(|| {
        Error::invalid(
            "coupling.type",
            "not \"resolved\"",
            "\"resolved\" (the forces are the immersed-boundary coupling's)",
        )
    })?;
    Ok(ib.diagnostics.iter().map(|d| d.force).collect())
}

/// Step the driver until the particle forces are steady (or `stop.max_steps`), checking
/// every `stop.window` steps: the largest change of a force component over the window,
/// over the largest force magnitude, below `stop.tolerance` once `stop.min_steps` are done.
pub fn run_to_steady(sim: &mut Simulation, stop: SteadyStop) -> Result<SteadyRun> {
    let window = stop.window.max(1);
    let mut reference: Option<Vec<[f64; 3]>> = None;
    let mut last_change = f64::INFINITY;
    let mut steps = 0;
    while steps < stop.max_steps {
        sim.step()?;
        steps += 1;
        if steps % window != 0 {
            continue;
        }
        let now = forces(sim)?;
        if let Some(previous) = &reference {
            last_change = relative_change(&now, previous);
        }
        reference = Some(now);
        if steps >= stop.min_steps && last_change < stop.tolerance {
            return Ok(SteadyRun {
                forces: forces(sim)?,
                steps,
                converged: true,
                last_change,
            });
        }
    }
    Ok(SteadyRun {
        forces: forces(sim)?,
        steps,
        converged: false,
        last_change,
    })
}

/// Largest component change between two force lists over the largest force magnitude.
pub fn relative_change(now: &[[f64; 3]], previous: &[[f64; 3]]) -> f64 {
    let scale = now
        .iter()
        .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let change = now
        .iter()
        .zip(previous)
        .flat_map(|(a, b)| (0..3).map(move |d| (a[d] - b[d]).abs()))
        .fold(0.0, f64::max);
    change / scale
}

/// Lateral boundaries of a box around fixed spheres in a stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lateral {
    /// Free-slip walls.
    Slip,
    /// Periodic: with the sphere on the box axis the same flow as slip walls (the
    /// mid-planes between periodic images are mirror planes), and the pressure
    /// equation is solved by FFT across the stream.
    Periodic,
}

impl Lateral {
    /// The fluid boundary of the four side faces.
    pub fn fluid_boundary(self) -> FluidBoundary {
        match self {
            Lateral::Slip => FluidBoundary::Slip,
            Lateral::Periodic => FluidBoundary::Periodic,
        }
    }
}

/// Fixed spheres in a uniform stream along +x (the isolated sphere of ib-drag and the
/// spheres of wake-drag): cells of `h`, the fluid starting at and entering with `speed`
/// through a uniform inlet at -x, `lateral` on the four side faces. The spheres are fixed,
/// so their particle boundary does not matter ("reflect": the DEM refuses a periodic axis
/// shorter than 3 (d + skin), e.g. the 3 d and 4 d boxes).
pub fn uniform_stream(scene: &mut Scene, h: f64, speed: f64, lateral: Lateral) {
    scene.domain.particle_boundary = [ParticleBoundary::Reflect; 3];
    if let Some(f) = scene.fluid.as_mut() {
        f.cell_size = h;
        f.initial_velocity = Some([speed, 0.0, 0.0]);
        let b = &mut f.boundary;
        b.x_min = FluidBoundary::Inlet {
            profile: InletProfile::Uniform,
            mean_velocity: speed,
        };
        for face in [&mut b.y_min, &mut b.y_max, &mut b.z_min, &mut b.z_max] {
            *face = lateral.fluid_boundary();
        }
    }
}
