//! Integration tests of the fluid solver: refusals, boundary conditions, the
//! volume-averaging hooks, sampling and diagnostics. (Convergence against exact
//! solutions and Ghia's table is the `fluid-verification` benchmark.)

use proppant::fluid::{
    Boundaries, FaceBc, FluidSolver, Grid, InletProfile, MeanVelocityForcing, Numerics,
    VolumeAveraging,
};
use proptest::prelude::*;

const RHO: f64 = 1000.0;

/// Periodic (x, y) channel of gap 1 mm (`cells` across, along z) with no-slip walls.
fn channel(cells: usize, nx: usize, nu: f64) -> FluidSolver {
    let h = 1e-3 / cells as f64;
    let grid = Grid::new(nx, 1, cells, h, [0.0; 3]).unwrap();
    FluidSolver::new(grid, Boundaries::channel_z_walls(), RHO, RHO * nu).unwrap()
}

fn run_to(s: &mut FluidSolver, t_end: f64) {
    while s.time() < t_end {
        let rep = s.step_adaptive().unwrap();
        assert!(rep.projection.max_divergence_normalised <= 1e-8, "{rep:?}");
    }
}

#[test]
fn fixed_dt_breaking_the_cfl_bound_is_refused() {
    let mut s = channel(10, 4, 1e-5);
    s.set_velocity(|d, _| if d == 0 { 0.3 } else { 0.0 });
    let limit = s.stable_dt(s.numerics().cfl);
    let e = s.step(3.0 * limit).unwrap_err().to_string();
    assert!(e.contains("dt") && e.contains("CFL"), "{e}");
    s.step(0.9 * limit).unwrap();
    assert!(s.step(f64::NAN).is_err());
    assert!(s.step(-1.0).is_err());
}

#[test]
fn bad_inputs_are_refused_with_the_field_named() {
    let grid = Grid::new(4, 4, 4, 1e-3, [0.0; 3]).unwrap();
    let e = FluidSolver::new(grid, Boundaries::closed_box(), RHO, -1.0).unwrap_err();
    assert!(e.to_string().contains("viscosity"), "{e}");
    let e = FluidSolver::new(grid, Boundaries::closed_box(), 0.0, 1e-3).unwrap_err();
    assert!(e.to_string().contains("density"), "{e}");
    let mut s = FluidSolver::new(grid, Boundaries::closed_box(), RHO, 1e-3).unwrap();
    assert!(s
        .set_solid(vec![false; 3])
        .unwrap_err()
        .to_string()
        .contains("solid"));
    assert!(s.set_solid(vec![true; 64]).is_err());
    let bad_cfl = Numerics {
        cfl: 1.5,
        ..*s.numerics()
    };
    assert!(s
        .set_numerics(bad_cfl)
        .unwrap_err()
        .to_string()
        .contains("numerics.cfl"));
    let bad_tolerance = Numerics {
        viscous_tolerance: f64::NAN,
        ..*s.numerics()
    };
    assert!(s
        .set_numerics(bad_tolerance)
        .unwrap_err()
        .to_string()
        .contains("numerics.viscous_tolerance"));
    assert_eq!(
        s.numerics().cfl,
        0.5,
        "a refused setting leaves the numerics"
    );
    assert!(s
        .set_gravity([0.0, f64::INFINITY, 0.0])
        .unwrap_err()
        .to_string()
        .contains("fluid.gravity"));
    assert_eq!(s.gravity(), [0.0; 3]);
    s.set_volume_averaging(VolumeAveraging::ModelA);
    s.void_fraction_mut()[3] = 0.0;
    assert!(s
        .step(1e-6)
        .unwrap_err()
        .to_string()
        .contains("void_fraction"));
    s.void_fraction_mut()[3] = 1.0;
    s.momentum_source_mut()[1][0] = f64::INFINITY;
    assert!(s
        .step(1e-6)
        .unwrap_err()
        .to_string()
        .contains("momentum_source"));
    let e = s
        .set_mean_velocity_forcing(Some(MeanVelocityForcing {
            axis: 3,
            target: 1.0,
        }))
        .unwrap_err();
    assert!(e.to_string().contains("axis"), "{e}");
}

/// Model B (eq 3.19) with a uniform alpha: nu/alpha lap u = -g gives alpha times the
/// flow of the plain equations; Model A (eq 3.18) with uniform alpha is the plain flow.
#[test]
fn volume_averaged_models_with_uniform_void_fraction() {
    let nu = 1e-5;
    let flow = |model: VolumeAveraging, alpha: f64| {
        let mut s = channel(10, 2, nu);
        s.set_volume_averaging(model);
        s.void_fraction_mut().iter_mut().for_each(|a| *a = alpha);
        s.void_fraction_previous_mut()
            .iter_mut()
            .for_each(|a| *a = alpha);
        s.set_gravity([12.0 * nu * 0.05 / 1e-6, 0.0, 0.0]).unwrap();
        run_to(&mut s, 3.0 * 1e-6 / nu);
        s.flow_rate(0, 0)
    };
    let q_off = flow(VolumeAveraging::Off, 1.0);
    let q_a = flow(VolumeAveraging::ModelA, 0.6);
    let q_b = flow(VolumeAveraging::ModelB, 0.6);
    assert!((q_a / q_off - 1.0).abs() < 1e-6, "{q_a} vs {q_off}");
    assert!((q_b / q_off - 0.6).abs() < 1e-4, "{q_b} vs 0.6 x {q_off}");
}

/// Continuity eq 3.17: after a step, div(alpha u) = -d(alpha)/dt to the pressure tolerance.
#[test]
fn changing_void_fraction_enters_continuity() {
    for model in [VolumeAveraging::ModelA, VolumeAveraging::ModelB] {
        let n = 16;
        let l = 1e-2;
        let grid = Grid::new(n, n, n, l / n as f64, [0.0; 3]).unwrap();
        let mut s = FluidSolver::new(grid, Boundaries::triply_periodic(), RHO, 1e-3).unwrap();
        s.set_volume_averaging(model);
        s.void_fraction_previous_mut()
            .iter_mut()
            .for_each(|a| *a = 0.8);
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let x = grid.cell_centre(i, j, k);
                    s.void_fraction_mut()[grid.idx(i, j, k)] = 0.8
                        + 0.05
                            * (2.0 * std::f64::consts::PI * x[0] / l).sin()
                            * (2.0 * std::f64::consts::PI * x[1] / l).cos();
                }
            }
        }
        let dt = 1e-3;
        let rep = s.step(dt).unwrap();
        let rate = 0.05 / dt;
        assert!(
            rep.projection.max_divergence <= 1e-8 * rate,
            "{model:?}: {rep:?}"
        );
        assert!(
            s.max_divergence() > 0.1 * rate,
            "d alpha/dt drives a divergent alpha u"
        );
    }
}

#[test]
fn momentum_source_acts_as_a_body_force_density() {
    let nu = 1e-5;
    let g = 12.0 * nu * 0.05 / 1e-6;
    let mut a = channel(10, 2, nu);
    a.set_gravity([g, 0.0, 0.0]).unwrap();
    let mut b = channel(10, 2, nu);
    b.momentum_source_mut()[0]
        .iter_mut()
        .for_each(|v| *v = RHO * g);
    run_to(&mut a, 2.0 * 1e-6 / nu);
    run_to(&mut b, 2.0 * 1e-6 / nu);
    let (qa, qb) = (a.flow_rate(0, 0), b.flow_rate(0, 0));
    assert!((qa / qb - 1.0).abs() < 1e-9, "{qa} {qb}");
}

/// Steady forced Poiseuille: wall shear balances the forcing (tau = rho G a / 2 per wall),
/// the viscous term at the centre is -rho G, the resolved pressure gradient is zero.
#[test]
fn poiseuille_diagnostics_balance() {
    let nu = 3e-5;
    let mut s = channel(20, 4, nu);
    s.set_mean_velocity_forcing(Some(MeanVelocityForcing {
        axis: 0,
        target: 0.3,
    }))
    .unwrap();
    s.set_velocity(|d, _| if d == 0 { 0.3 } else { 0.0 });
    run_to(&mut s, 1.5 * 1e-6 / nu);
    let g = s.forcing_acceleration();
    let tau_wall = RHO * g * 1e-3 / 2.0;
    let tau = s.wall_shear_stress(2, 0).unwrap();
    assert!(
        (tau[0] / tau_wall - 1.0).abs() < 0.01,
        "{tau:?} vs {tau_wall}"
    );
    let centre = s.grid().idx(1, 0, 10);
    let visc = s.viscous_term(centre);
    assert!(
        (visc[0] / (-RHO * g) - 1.0).abs() < 1e-6,
        "{visc:?} vs {}",
        -RHO * g
    );
    let gp = s.pressure_gradient(centre);
    assert!(gp[0].abs() < 1e-6 * RHO * g, "{gp:?}");
    assert!(s.wall_shear_stress(0, 0).is_none(), "x faces are periodic");
    // KE of the discrete profile and the flow rate through every plane
    let q0 = s.flow_rate(0, 0);
    assert!((q0 / (0.3 * 1e-3 * s.grid().h) - 1.0).abs() < 1e-9);
    assert!(s.kinetic_energy() > 0.5 * RHO * 0.3 * 0.3 * 4.0 * s.grid().h * 1e-3 * s.grid().h);
    let drop = s.pressure_drop_x();
    assert!(
        (drop / (RHO * g * 4.0 * s.grid().h) - 1.0).abs() < 1e-6,
        "{drop}"
    );
}

/// A pressure-driven channel between a fixed inlet pressure and an outlet: flow rate of
/// plane Poiseuille, q = dp a^3 / (12 mu L) per unit width.
#[test]
fn fixed_pressure_faces_drive_poiseuille_flow() {
    let (cells, a, nu) = (16, 1e-3, 1e-4);
    let h = a / cells as f64;
    let nx = 3 * cells;
    let grid = Grid::new(nx, 1, cells, h, [0.0; 3]).unwrap();
    let mut b = Boundaries::channel_z_walls();
    let dp = 1.0;
    b.faces[0] = FaceBc::FixedPressure(dp);
    b.faces[1] = FaceBc::Outlet;
    let mut s = FluidSolver::new(grid, b, RHO, RHO * nu).unwrap();
    // Stokes regime: 1000 implicit steps of a^2 / (200 nu) (5 viscous times) reach steady state
    for _ in 0..1000 {
        let rep = s.step(0.005 * a * a / nu).unwrap();
        assert!(rep.projection.max_divergence_normalised <= 1e-8, "{rep:?}");
    }
    let q = s.flow_rate(0, nx / 2) / h;
    let length = nx as f64 * h;
    let q_exact = dp * a.powi(3) / (12.0 * RHO * nu * length);
    // discrete plane Poiseuille: q_h = q (1 + 2 h^2 / a^2) (+0.8 % at 16 cells): within 1 %
    assert!((q / q_exact - 1.0).abs() < 0.01, "{q} vs {q_exact}");
}

#[test]
fn slip_walls_keep_a_plug_flow_and_inlet_fields_are_imposed() {
    let grid = Grid::new(8, 1, 8, 1e-4, [0.0; 3]).unwrap();
    let mut b = Boundaries::channel_z_walls();
    b.faces[4] = FaceBc::Slip;
    b.faces[5] = FaceBc::Slip;
    let mut s = FluidSolver::new(grid, b.clone(), RHO, 1e-3).unwrap();
    s.set_velocity(|d, _| if d == 0 { 0.01 } else { 0.0 });
    for _ in 0..50 {
        s.step_adaptive().unwrap();
    }
    for k in 0..8 {
        assert!((s.velocity()[0].get(3, 0, k) - 0.01).abs() < 1e-12);
    }
    // an inlet field (one velocity per boundary cell) is what the x_min face carries
    let field: Vec<[f64; 3]> = (0..8).map(|k| [0.001 * (k + 1) as f64, 0.0, 0.0]).collect();
    b.faces[0] = FaceBc::Inlet(InletProfile::Field(field));
    b.faces[1] = FaceBc::Outlet;
    let mut s = FluidSolver::new(grid, b.clone(), RHO, 1e-3).unwrap();
    s.step(1e-4).unwrap();
    for k in 0..8 {
        assert_eq!(s.velocity()[0].get(0, 0, k), 0.001 * (k + 1) as f64);
    }
    b.faces[0] = FaceBc::Inlet(InletProfile::Field(vec![[0.0; 3]; 3]));
    assert!(FluidSolver::new(grid, b, RHO, 1e-3).is_err());
}

#[test]
fn sampling_is_exact_for_linear_fields() {
    let grid = Grid::new(8, 8, 8, 0.1, [0.0; 3]).unwrap();
    let mut s = FluidSolver::new(grid, Boundaries::triply_periodic(), RHO, 1e-3).unwrap();
    s.set_velocity(|d, x| match d {
        0 => 1.0 + 2.0 * x[1] + 3.0 * x[2],
        1 => -1.0 + 0.5 * x[0],
        _ => 0.25 * x[0] - x[1],
    });
    let p = [0.37, 0.41, 0.33];
    let v = s.velocity_at(p);
    let exact = [
        1.0 + 2.0 * p[1] + 3.0 * p[2],
        -1.0 + 0.5 * p[0],
        0.25 * p[0] - p[1],
    ];
    for d in 0..3 {
        assert!((v[d] - exact[d]).abs() < 1e-12, "{v:?} vs {exact:?}");
    }
    let c = grid.idx(3, 4, 2);
    let x = grid.cell_centre(3, 4, 2);
    let cv = s.cell_velocity(c);
    assert!((cv[0] - (1.0 + 2.0 * x[1] + 3.0 * x[2])).abs() < 1e-12);
    assert!((cv[1] - (-1.0 + 0.5 * x[0])).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    /// After `project`, max|div u| h / U <= 1e-8 for any velocity field, solid mask and
    /// boundary set (the documented pressure tolerance is 1e-10 in these units).
    #[test]
    fn projection_makes_any_field_divergence_free(
        seed in 0u64..10_000,
        solid_fraction in 0.0f64..0.3,
        outlet in any::<bool>(),
        periodic_y in any::<bool>(),
    ) {
        let grid = Grid::new(12, 10, 8, 1e-3, [0.0; 3]).unwrap();
        let mut b = Boundaries::closed_box();
        if periodic_y {
            b.faces[2] = FaceBc::Periodic;
            b.faces[3] = FaceBc::Periodic;
        }
        if outlet {
            b.faces[0] = FaceBc::Inlet(InletProfile::Uniform(0.1));
            b.faces[1] = FaceBc::Outlet;
        }
        let mut s = FluidSolver::new(grid, b, RHO, 1e-3).unwrap();
        let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let mut rnd = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let solid: Vec<bool> = (0..grid.cells()).map(|c| c % 12 > 1 && c % 12 < 10 && rnd() < solid_fraction).collect();
        s.set_solid(solid).unwrap();
        let vals: Vec<f64> = (0..3 * 2000).map(|_| rnd() - 0.5).collect();
        s.set_velocity(|d, x| vals[(d * 997 + ((x[0] * 7e3) as usize) * 31 + ((x[1] * 1e4) as usize) * 7 + (x[2] * 3e4) as usize) % vals.len()]);
        let rep = s.project(1e-3).unwrap();
        prop_assert!(rep.max_divergence_normalised <= 1e-8, "{:?}", rep);
        let u = s.velocity_scale();
        prop_assert!(s.max_divergence() * grid.h / u <= 1e-8);
    }
}

/// The mean-velocity lead raises the predictor's bulk target by what a later coupling
/// stage removes: with nothing removed the field ends the step at target + lead; a
/// non-finite lead is refused by name.
#[test]
fn mean_velocity_lead_raises_the_bulk_target() {
    let mut s = channel(10, 2, 1e-4);
    s.set_mean_velocity_forcing(Some(MeanVelocityForcing {
        axis: 0,
        target: 0.3,
    }))
    .unwrap();
    s.set_velocity(|d, _| if d == 0 { 0.3 } else { 0.0 });
    let dt = 0.5 * s.stable_dt(0.5);
    s.step(dt).unwrap();
    assert!((s.bulk_velocity(0) / 0.3 - 1.0).abs() < 1e-12);
    s.set_mean_velocity_lead(0.01).unwrap();
    s.step(dt).unwrap();
    assert!(
        (s.bulk_velocity(0) / 0.31 - 1.0).abs() < 1e-12,
        "{}",
        s.bulk_velocity(0)
    );
    let err = s.set_mean_velocity_lead(f64::NAN).unwrap_err().to_string();
    assert!(err.contains("mean_velocity_lead"), "{err}");
}
