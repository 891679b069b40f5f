//! Shared by the unresolved CFD-DEM benchmarks (seed sections 4.2.1-4.2.2.3): each keeps its
//! scene file in its folder (`validation/benchmarks/<name>/scene.toml`); this module parses
//! it, lets the benchmark change the parameter it varies on the parsed [`Scene`], builds it
//! through [`proppant::scene::build`] and steps the [`Simulation`] to the scene's end time
//! with the end test of `proppant run` ([`running`]), so a benchmark runs what a user runs.

use proppant::correlations::SettlingSphere;
use proppant::coupling::unresolved::UnresolvedCoupling;
use proppant::dem::DemSystem;
use proppant::fluid::FluidSolver;
use proppant::scene::schema::{Coupling, TimeStep};
use proppant::scene::{Scene, Simulation};
use proppant::{Error, Result};
use std::path::Path;

/// Parse and validate a benchmark's scene text; `file` is its path from the repository root
/// (named in every error).
pub fn parse(text: &str, file: &str) -> Result<Scene> {
    Scene::from_toml_str(text, file)
}

/// Validate a (changed) scene again and build it as `proppant run` does.
pub fn build(scene: &Scene, file: &str) -> Result<Simulation> {
    proppant::scene::validate::validate(scene, file)?;
    proppant::scene::build(scene, Path::new(file))
}

/// Whether `proppant run` would take another step: the simulated time is below the scene's
/// end time by more than a millionth of a step (the end test of `src/scene/run.rs`).
pub fn running(sim: &Simulation) -> bool {
    sim.time() < sim.scene().time.end - 1e-6 * sim.dt()
}

fn missing(what: &str) -> Error {
    Error::Fault(format!("the benchmark scene has no {what}"))
}

/// The DEM system of a built scene (an error if the scene has no particles).
pub fn dem(sim: &Simulation) -> Result<&DemSystem> {
    sim.dem().ok_or_else(|| missing("particles"))
}

/// The fluid of a built scene (an error if the scene has no `[fluid]`).
pub fn fluid(sim: &Simulation) -> Result<&FluidSolver> {
    sim.fluid().ok_or_else(|| missing("[fluid]"))
}

/// The unresolved coupling of a built scene.
pub fn coupling(sim: &Simulation) -> Result<&UnresolvedCoupling> {
    sim.unresolved()
        .ok_or_else(|| missing("unresolved [coupling]"))
}

/// Cells per axis so that `cells * h` covers at least `length` (at least 3 cells).
pub fn cells_covering(length: f64, h: f64) -> usize {
    ((length / h - 1e-9).ceil() as usize).max(3)
}

/// Cubic cells of edge `h` over a cubic box of whole cells covering `length` (the seed's
/// 8 mm box at any mesh ratio); returns the box edge `n h` [m].
pub fn set_cubic_grid(scene: &mut Scene, h: f64, length: f64) -> Result<f64> {
    let n = cells_covering(length, h);
    let side = n as f64 * h;
    let fluid = scene.fluid.as_mut().ok_or_else(|| missing("[fluid]"))?;
    fluid.cell_size = h;
    scene.domain.size = [side; 3];
    Ok(side)
}

/// The scene's unresolved coupling section, to change its model, drag, scheme or interval.
pub fn unresolved_section(scene: &mut Scene) -> Result<&mut Coupling> {
    match &mut scene.coupling {
        c @ Coupling::Unresolved { .. } => Ok(c),
        _ => Err(missing("unresolved [coupling]")),
    }
}

/// Set the DEM step [s] and the DEM steps per CFD step.
pub fn set_time_steps(scene: &mut Scene, dem_dt: f64, steps_per_cfd_step: usize) -> Result<()> {
    scene.time.dem_dt = TimeStep::Fixed(dem_dt);
    if let Coupling::Unresolved { interval, .. } = unresolved_section(scene)? {
        *interval = steps_per_cfd_step;
    }
    Ok(())
}

/// Set the density of the scene's first material [kg/m^3].
pub fn set_particle_density(scene: &mut Scene, density: f64) -> Result<()> {
    let material = scene
        .materials
        .first_mut()
        .ok_or_else(|| missing("[[materials]]"))?;
    material.density = density;
    Ok(())
}

/// The settling sphere of the scene's first particle group in its fluid (for the terminal
/// velocity of eqs 1.1-1.3 and the Stokes number of eq 4.2).
pub fn settling_sphere(scene: &Scene) -> Result<SettlingSphere> {
    let group = scene
        .particles
        .first()
        .ok_or_else(|| missing("particles"))?;
    let material = scene
        .materials
        .iter()
        .find(|m| m.name == group.material)
        .ok_or_else(|| missing("material of the first particle group"))?;
    let fluid = scene.fluid.as_ref().ok_or_else(|| missing("[fluid]"))?;
    let g = scene.gravity;
    Ok(SettlingSphere {
        particle_diameter: group
            .diameter
            .ok_or_else(|| missing("single particle diameter"))?,
        particle_density: material.density,
        fluid_density: fluid.density,
        fluid_viscosity: fluid.viscosity,
        gravity: (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt(),
    })
}
