//! Shared set-up of the unresolved CFD-DEM benchmarks (seed sections 4.2.1-4.2.2.3):
//! the Table 4.1 materials and a builder of the coupled box.

use proppant::coupling::unresolved::{CoupledSimulation, CouplingSettings};
use proppant::dem::{
    Boundary, DemParameters, DemSystem, Domain, Interaction, Material, MaterialTable, ParticleInit,
    PlaneWall, TimeStep, Wall, WallShape,
};
use proppant::fluid::{Boundaries, FaceBc, FluidSolver, Grid};
use proppant::Result;

/// Table 4.1: particle diameter [m].
pub const PARTICLE_DIAMETER: f64 = 500e-6;
/// Table 4.1: fluid dynamic viscosity [Pa s].
pub const FLUID_VISCOSITY: f64 = 0.003;
/// Table 4.1: fluid density [kg/m^3].
pub const FLUID_DENSITY: f64 = 1000.0;
/// Table 4.1: Young's modulus [Pa].
pub const YOUNGS_MODULUS: f64 = 5e6;
/// Table 4.1: Poisson ratio.
pub const POISSON_RATIO: f64 = 0.3;
/// Table 4.1: contact friction.
pub const FRICTION: f64 = 0.6;
/// Section 4.2.1: restitution coefficient of the contacts.
pub const RESTITUTION: f64 = 0.051;
/// Gravity along -z [m/s^2].
pub const GRAVITY: f64 = 9.81;

/// Fluid faces of the single-particle box (section 4.2.1): no-slip at z_min; the seed's
/// zero-gradient faces are modelled as slip side walls and a zero-gradient outlet with
/// p = 0 on top (a zero-gradient pressure on the sides would not hold hydrostatics).
pub fn single_particle_fluid_faces() -> Boundaries {
    Boundaries {
        faces: [
            FaceBc::Slip,
            FaceBc::Slip,
            FaceBc::Slip,
            FaceBc::Slip,
            FaceBc::NO_SLIP,
            FaceBc::Outlet,
        ],
    }
}

/// A cubic-cell grid of `cells` cells of edge `h` with its corner at the origin.
pub fn grid(cells: [usize; 3], h: f64) -> Result<Grid> {
    Grid::new(cells[0], cells[1], cells[2], h, [0.0; 3])
}

/// Cells per axis so that `cells * h` covers at least `length` (at least 3 cells).
pub fn cells_covering(length: f64, h: f64) -> usize {
    ((length / h - 1e-9).ceil() as usize).max(3)
}

/// A DEM system of one material (Table 4.1 with density `particle_density`) in `domain`,
/// fixed time step `dt`.
pub fn dem_system(particle_density: f64, domain: Domain, dt: f64) -> Result<DemSystem> {
    let material = Material::new(particle_density, YOUNGS_MODULUS, POISSON_RATIO)?;
    let table = MaterialTable::single(material, Interaction::new(RESTITUTION, FRICTION, 0.0)?);
    let params = DemParameters::default()
        .with_gravity([0.0, 0.0, -GRAVITY])
        .with_time_step(TimeStep::Fixed(dt));
    DemSystem::new(table, domain, params)
}

/// One particle of diameter d released at rest at `position` in a closed box with a DEM
/// plane wall at z = 0, coupled to a fluid on `grid` with the single-particle faces.
pub fn single_particle(
    grid: Grid,
    particle_density: f64,
    position: [f64; 3],
    dem_dt: f64,
    settings: CouplingSettings,
) -> Result<CoupledSimulation> {
    let ext = grid.extent();
    let domain = Domain::new([0.0; 3], ext, [Boundary::Open; 3])?;
    let mut dem = dem_system(particle_density, domain, dem_dt)?;
    dem.add_wall(Wall::new(
        WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0])?),
        0,
    ))?;
    dem.add_particle(ParticleInit::at(position, 0.5 * PARTICLE_DIAMETER, 0))?;
    let fluid = FluidSolver::new(
        grid,
        single_particle_fluid_faces(),
        FLUID_DENSITY,
        FLUID_VISCOSITY,
    )?;
    CoupledSimulation::new(fluid, dem, settings)
}
