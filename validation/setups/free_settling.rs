//! A free resolved sphere settling from rest (issue 7, Done-when): d = 0.5 mm,
//! rho_p = 2600 kg/m^3 in the seed's Table 4.5 fluid (rho_f = 1000 kg/m^3, mu = 0.003 Pa s),
//! against the terminal velocity of the Clift, Grace & Weber (1978) drag (eq 1.1 with
//! `correlations::clift_grace_weber_drag_coefficient`): v_t = 0.04471 m/s, Re_p = 7.45.
//!
//! The box has no walls: periodic along x and y (lateral period W) and along z (height H)
//! with zero net volume flux along z (mean-velocity forcing at 0, so the displaced fluid
//! flows back as in a closed container); blockage (pi/4) (d/W)^2. Newton's law per step
//! ([`step_free_spheres`]): hydrodynamic force by momentum exchange with the internal-fluid
//! term, buoyancy eq 3.34, weight. Run it with [`run_free_settling`] on a
//! [`FreeSettlingSetup`] ([`FULL_SIZE`] is the Done-when box); [`run_free_array`] settles a
//! sphere in a periodic array. Used by `ib-drag-verification` and
//! `validation/tests/resolved_free_settling.rs`; the box study that chose [`FULL_SIZE`] is in
//! `validation/benchmarks/ib_drag_verification/README.md`.

use proppant::correlations::{terminal_velocity, SettlingSphere, SingleSphereDrag};
use proppant::coupling::resolved::{step_free_spheres, FreeSphere, FreeSphereBuffers, IbCoupling};
use proppant::fluid::{
    Boundaries, FluidSolver, Grid, MeanVelocityForcing, Numerics, ViscousScheme,
};
use proppant::Result;

/// Sphere diameter [m].
pub const DIAMETER: f64 = 5.0e-4;
/// Sphere density [kg/m^3].
pub const PARTICLE_DENSITY: f64 = 2600.0;
/// Fluid density [kg/m^3] (seed Table 4.5).
pub const FLUID_DENSITY: f64 = 1000.0;
/// Dynamic viscosity [Pa s] (seed Table 4.5).
pub const VISCOSITY: f64 = 0.003;

/// The box and run length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeSettlingSetup {
    /// Cells per diameter.
    pub cells_per_diameter: f64,
    /// Lateral period W / d (x and y).
    pub lateral: f64,
    /// Vertical period H / d.
    pub height: f64,
    /// Simulated time from rest [s].
    pub duration: f64,
}

/// The Done-when configuration (issue 7): 10 cells per diameter, periodic 12 d x 12 d
/// laterally (blockage 0.55 %), 16 d vertically, 0.12 s from rest (box study in
/// `validation/benchmarks/ib_drag_verification/README.md`).
pub const FULL_SIZE: FreeSettlingSetup = FreeSettlingSetup {
    cells_per_diameter: 10.0,
    lateral: 12.0,
    height: 16.0,
    duration: 0.12,
};

/// What the run gave.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSettlingRun {
    /// Settling speed at the end [m/s].
    pub velocity: f64,
    /// Terminal velocity of the Clift-Grace-Weber drag [m/s].
    pub reference: f64,
    /// Relative change of the speed over the last 10 % of the run (convergence).
    pub last_change: f64,
    /// (time [s], speed [m/s]) every 1/20 of the run.
    pub history: Vec<(f64, f64)>,
    pub fall_diameters: f64,
    pub reynolds: f64,
    pub cells: usize,
    pub steps: usize,
    /// Blockage (pi/4) (d/W)^2.
    pub blockage: f64,
}

/// Terminal velocity of the Clift-Grace-Weber drag at the Done-when properties [m/s].
pub fn reference_velocity() -> Result<f64> {
    let sphere = SettlingSphere::new(DIAMETER, PARTICLE_DENSITY, FLUID_DENSITY, VISCOSITY);
    terminal_velocity(&sphere, SingleSphereDrag::CliftGraceWeber)
}

/// Settle one free sphere from rest; `progress(fraction, speed [m/s])` is called every 1/20
/// of the run.
pub fn run_free_settling(
    setup: FreeSettlingSetup,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<FreeSettlingRun> {
    let h = DIAMETER / setup.cells_per_diameter;
    let n = (setup.lateral * setup.cells_per_diameter).round() as usize;
    let nz = (setup.height * setup.cells_per_diameter).round() as usize;
    let grid = Grid::new(n, n, nz, h, [0.0; 3])?;
    let mut fluid = zero_flux_periodic_fluid(grid, FLUID_DENSITY, VISCOSITY)?;
    let reference = reference_velocity()?;
    let e = fluid.grid().extent();
    let mut ib = IbCoupling::new(&fluid);
    ib.gravity = [0.0, 0.0, -9.81];
    // Start near the top, off the grid's symmetry points by a fraction of a cell.
    let start = [
        0.5 * e[0] + 0.013 * h,
        0.5 * e[1] - 0.021 * h,
        e[2] - 1.5 * DIAMETER,
    ];
    let mut spheres = [FreeSphere {
        position: start,
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
        radius: 0.5 * DIAMETER,
        density: PARTICLE_DENSITY,
    }];
    let mut buffers = FreeSphereBuffers::default();
    // Explicit viscous limit h^2 / (16 nu) with a 5 % margin; CFL 0.3 at the reference speed.
    let nu = VISCOSITY / FLUID_DENSITY;
    let dt = (0.95 * h * h / (16.0 * nu)).min(0.3 * h / reference);
    let steps = (setup.duration / dt).ceil() as usize;
    let mut history = Vec::new();
    let sample = (steps / 20).max(1);
    let tail_start = steps - steps / 10;
    let mut tail_speed = 0.0;
    for k in 1..=steps {
        step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt)?;
        let speed = -spheres[0].velocity[2];
        if k == tail_start {
            tail_speed = speed;
        }
        if k % sample == 0 {
            history.push((k as f64 * dt, speed));
            progress(k as f64 / steps as f64, speed);
        }
    }
    let velocity = -spheres[0].velocity[2];
    let fall = start[2] - spheres[0].position[2];
    Ok(FreeSettlingRun {
        velocity,
        reference,
        last_change: (velocity - tail_speed) / velocity,
        history,
        fall_diameters: fall / DIAMETER,
        reynolds: FLUID_DENSITY * velocity * DIAMETER / VISCOSITY,
        cells: n * n * nz,
        steps,
        blockage: std::f64::consts::PI / 4.0 / (setup.lateral * setup.lateral),
    })
}

/// A free sphere settling through a simple-cubic periodic array of its images in the
/// Stokes limit (what it gave).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeArrayRun {
    /// K = v_Stokes / v: the drag factor the free sphere settled at.
    pub k: f64,
    pub cells_per_diameter: f64,
    pub cells_per_side: usize,
    pub steps: usize,
    pub converged: bool,
    pub reynolds: f64,
}

/// A free sphere (rho_p = 2600 kg/m^3 in a rho_f = 1000 kg/m^3, mu = 1 Pa s fluid: Re_p ~ 1e-3)
/// settling from rest in a triply periodic cube of solid fraction `c` with zero net volume
/// flux, at `offset` cells from the box centre. In the zero-flux frame a settling periodic
/// array is the fixed array of Zick & Homsy (1982) seen from the particles, so the steady
/// settling speed is v = v_Stokes / K(c), v_Stokes = (rho_p - rho_f) g d^2 / (18 mu)
/// (Hasimoto 1959; Zick & Homsy 1982); K = v_Stokes / v is returned. Stops when v changed by
/// less than 2e-5 relative over 50 steps (after 200), or at `max_steps`.
pub fn run_free_array(
    c: f64,
    cells: f64,
    offset: [f64; 3],
    max_steps: usize,
) -> Result<FreeArrayRun> {
    let diameter = 1.0e-3;
    let (density, viscosity, g) = (1000.0, 1.0, 9.81);
    let box_side = diameter * (std::f64::consts::PI / (6.0 * c)).cbrt();
    let n = (cells * box_side / diameter).round().max(1.0) as usize;
    let h = box_side / n as f64;
    let grid = Grid::new(n, n, n, h, [0.0; 3])?;
    let mut fluid = zero_flux_periodic_fluid(grid, density, viscosity)?;
    let mut ib = IbCoupling::new(&fluid);
    ib.gravity = [0.0, 0.0, -g];
    let mut spheres = [FreeSphere {
        position: std::array::from_fn(|a| 0.5 * box_side + offset[a] * h),
        velocity: [0.0; 3],
        angular_velocity: [0.0; 3],
        radius: 0.5 * diameter,
        density: PARTICLE_DENSITY,
    }];
    let mut buffers = FreeSphereBuffers::default();
    let dt = 0.95 * h * h * density / (16.0 * viscosity);
    // Stokes terminal velocity, seed eq 1.1 with C_D = 24 / Re_p.
    let v_stokes = (PARTICLE_DENSITY - density) * g * diameter * diameter / (18.0 * viscosity);
    let (mut steps, mut previous, mut converged) = (0, f64::NAN, false);
    while steps < max_steps {
        step_free_spheres(&mut fluid, &mut ib, &mut spheres, &mut buffers, dt)?;
        steps += 1;
        if steps % 50 == 0 {
            let v = -spheres[0].velocity[2];
            if steps >= 200 && ((v - previous) / v).abs() < 2e-5 {
                converged = true;
                break;
            }
            previous = v;
        }
    }
    let v = -spheres[0].velocity[2];
    Ok(FreeArrayRun {
        k: v_stokes / v,
        cells_per_diameter: diameter / h,
        cells_per_side: n,
        steps,
        converged,
        reynolds: density * v * diameter / viscosity,
    })
}

/// A triply periodic fluid with zero net vertical flux (the frame of a settling sphere)
/// and the explicit viscous term (the IB forcing study is in validation/benchmarks/ib_drag_verification/README.md).
fn zero_flux_periodic_fluid(grid: Grid, density: f64, viscosity: f64) -> Result<FluidSolver> {
    let mut fluid = FluidSolver::new(grid, Boundaries::triply_periodic(), density, viscosity)?;
    fluid.set_numerics(Numerics {
        viscous_scheme: ViscousScheme::Explicit,
        check_direct_solve: false,
        ..*fluid.numerics()
    })?;
    fluid.set_mean_velocity_forcing(Some(MeanVelocityForcing {
        axis: 2,
        target: 0.0,
    }))?;
    Ok(fluid)
}
