//! proppant's side of `benches/peers/openfoam_channel.sh`: the seed's laminar plane
//! channel (gap a = 1 mm along z between no-slip walls, periodic in x and y, nu = 3e-6 m^2/s,
//! bulk velocity 0.3 m/s held by mean-velocity forcing, Re = 2 u a / nu = 200 by eq 2.7),
//! from plug flow to t_end, on cubic cells of h = a / 20.
//!
//! Usage: `cargo run --release --example fluid_channel -- [nx ny nz t_end]`
//! (default 150 30 20 0.1: 7.5 x 1.5 x 1 mm). Prints one `key=value` line.

use proppant::fluid::{Boundaries, FluidSolver, Grid, MeanVelocityForcing};
use proppant_validation::benchmarks::fluid_verification::centre_quadratic;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, default: f64| -> Result<f64, Box<dyn std::error::Error>> {
        Ok(match args.get(i) {
            Some(a) => a.parse::<f64>()?,
            None => default,
        })
    };
    let (nx, ny, nz) = (
        num(0, 150.0)? as usize,
        num(1, 30.0)? as usize,
        num(2, 20.0)? as usize,
    );
    let t_end = num(3, 0.1)?;
    let (gap, u_bulk, nu, rho) = (1e-3, 0.3, 3e-6, 1000.0);
    let h = gap / nz as f64;
    let grid = Grid::new(nx, ny, nz, h, [0.0; 3])?;
    let mut s = FluidSolver::new(grid, Boundaries::channel_z_walls(), rho, rho * nu)?;
    s.set_mean_velocity_forcing(Some(MeanVelocityForcing {
        axis: 0,
        target: u_bulk,
    }))?;
    s.set_velocity(|d, _| if d == 0 { u_bulk } else { 0.0 });
    let start = Instant::now();
    let mut worst_residual: f64 = 0.0;
    let mut worst_div: f64 = 0.0;
    let mut solver = "";
    while s.time() < t_end - 1e-15 {
        let rep = s.step_adaptive()?;
        worst_residual = worst_residual.max(rep.projection.residual);
        worst_div = worst_div.max(rep.projection.max_divergence_normalised);
        solver = rep.projection.solver;
    }
    let wall = start.elapsed().as_secs_f64();
    // x-y averaged profile at cell centres, centre line by the quadratic through the 3 nearest
    let u = &s.velocity()[0];
    let profile: Vec<f64> = (0..nz)
        .map(|k| {
            let mut sum = 0.0;
            for j in 0..ny {
                for i in 0..nx {
                    sum += u.get(i, j, k);
                }
            }
            sum / (nx * ny) as f64
        })
        .collect();
    let centre = centre_quadratic(&profile, h, 0.5 * gap);
    let cells = grid.cells();
    let ns = wall * 1e9 / (cells as f64 * s.steps() as f64);
    println!(
        "proppant cells={cells} steps={} wall_s={wall:.3} ns_per_cell_step={ns:.1} centreline_over_ubulk={:.6} \
         centreline_err_pct={:.4} dpdx_over_analytic={:.6} pressure_solver={solver} max_pressure_residual={worst_residual:.3e} \
         max_div_h_over_U={worst_div:.3e}",
        s.steps(),
        centre / u_bulk,
        100.0 * (centre / (1.5 * u_bulk) - 1.0).abs(),
        s.forcing_acceleration() / (12.0 * nu * u_bulk / (gap * gap)),
    );
    Ok(())
}
