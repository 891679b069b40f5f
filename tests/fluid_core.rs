//! Core checks of the fluid solver: Poiseuille (periodic + forcing), projection.

use proppant::fluid::{Boundaries, FluidSolver, Grid, MeanVelocityForcing};

/// Steady plane Poiseuille between no-slip walls at z = 0 and z = a, periodic in x and y,
/// held at bulk velocity u_mean by mean-velocity forcing. Returns the solver at steady state.
fn forced_channel(cells_across: usize, u_mean: f64, reynolds: f64) -> FluidSolver {
    let a = 1e-3;
    let h = a / cells_across as f64;
    let grid = Grid::new(4, 1, cells_across, h, [0.0; 3]).unwrap();
    let rho = 1000.0;
    let nu = u_mean * a / reynolds;
    let mut s = FluidSolver::new(grid, Boundaries::channel_z_walls(), rho, rho * nu).unwrap();
    s.set_mean_velocity_forcing(Some(MeanVelocityForcing {
        axis: 0,
        target: u_mean,
    }))
    .unwrap();
    s.set_velocity(|d, _| if d == 0 { u_mean } else { 0.0 });
    // about 6 viscous times a^2 / nu
    let t_end = 6.0 * a * a / nu;
    while s.time() < t_end {
        let rep = s.step_adaptive().unwrap();
        assert!(rep.projection.max_divergence_normalised < 1e-8, "{rep:?}");
    }
    s
}

#[test]
fn periodic_forced_poiseuille_centreline() {
    let u_mean = 0.3;
    let s = forced_channel(20, u_mean, 10.0);
    let a = 1e-3;
    // quadratic through the 4 central faces (the discrete profile is a parabola)
    let uc = s.velocity_at([0.5e-3, 0.5e-3 * s.grid().h, 0.5 * a])[0];
    let err = (uc / (1.5 * u_mean) - 1.0).abs();
    eprintln!(
        "centreline {uc} ratio {} G {}",
        uc / u_mean,
        s.forcing_acceleration()
    );
    assert!(err < 0.005, "centreline {uc} vs {}", 1.5 * u_mean);
}
