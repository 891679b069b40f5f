//! The IB coupling on the fluid solver: refusals, momentum conservation, symmetry.

use proppant::coupling::resolved::{IbCoupling, ParticleView};
use proppant::fluid::{
    Boundaries, FluidSolver, Grid, MeanVelocityForcing, Numerics, ViscousScheme,
};
use proppant_validation::benchmarks::ib_drag_verification::run_array;

fn periodic_fluid(n: usize, h: f64) -> FluidSolver {
    let grid = Grid::new(n, n, n, h, [0.0; 3]).unwrap();
    let mut fluid = FluidSolver::new(grid, Boundaries::triply_periodic(), 1000.0, 1.0).unwrap();
    fluid
        .set_numerics(Numerics {
            viscous_scheme: ViscousScheme::Explicit,
            ..*fluid.numerics()
        })
        .unwrap();
    fluid
}

#[test]
fn refuses_gravity_in_the_fluid_and_coarse_particles() {
    let mut fluid = periodic_fluid(12, 1e-4);
    let mut ib = IbCoupling::new(&fluid);
    let pos = [[6e-4; 3]];
    let zero = [[0.0; 3]];
    let dt = 1e-6;
    // 7 cells per diameter: refused, naming the ratio.
    let err = ib
        .step(
            &mut fluid,
            dt,
            ParticleView {
                position: &pos,
                velocity: &zero,
                angular_velocity: &zero,
                radius: &[3.5e-4],
            },
        )
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("cells per particle diameter") && err.contains("7.000"),
        "{err}"
    );
    fluid.set_gravity([0.0, 0.0, -9.81]).unwrap();
    let err = ib
        .step(
            &mut fluid,
            dt,
            ParticleView {
                position: &pos,
                velocity: &zero,
                angular_velocity: &zero,
                radius: &[4.5e-4],
            },
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("fluid.gravity"), "{err}");
    // Mismatched slices are refused too.
    fluid.set_gravity([0.0; 3]).unwrap();
    let err = ib
        .step(
            &mut fluid,
            dt,
            ParticleView {
                position: &pos,
                velocity: &[],
                angular_velocity: &zero,
                radius: &[4.5e-4],
            },
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("particles.velocity"), "{err}");
}

/// At steady state the momentum the IB removes balances the driving pressure gradient
/// exactly (discrete momentum conservation of the periodic box), the drag is along the
/// flow, and the array drag is in the range of the Zick & Homsy value (7.44 at c = 0.216).
/// The superficial velocity of the field at the end of the coupled step (after the IB
/// imposition and its projection) is the forcing's target: the lead puts back what the
/// imposition removes (without it, 1-2 % below at this resolution).
#[test]
fn periodic_array_momentum_balance() {
    let run = run_array(0.216, 8.0, 3000).unwrap();
    assert!(run.converged, "{run:?}");
    // (to the lag of one step's lead behind a force still changing by < 2e-5 per window)
    assert!((run.bulk_end_ratio - 1.0).abs() < 1e-6, "{run:?}");
    assert!(
        ((run.k - run.k_from_gradient) / run.k).abs() < 1e-6,
        "{run:?}"
    );
    assert!(run.k > 0.7 * 7.442 && run.k < 1.3 * 7.442, "{run:?}");
}

#[test]
fn fixed_sphere_in_uniform_flow_feels_drag_along_the_flow_only() {
    let h = 1e-4;
    let mut fluid = periodic_fluid(12, h);
    fluid
        .set_mean_velocity_forcing(Some(MeanVelocityForcing {
            axis: 1,
            target: 1e-3,
        }))
        .unwrap();
    fluid.set_velocity(|d, _| if d == 1 { 1e-3 } else { 0.0 });
    let mut ib = IbCoupling::new(&fluid);
    let pos = [[6e-4; 3]];
    let zero = [[0.0; 3]];
    let dt = 0.9 * fluid.stable_dt(0.5);
    for _ in 0..200 {
        ib.step(
            &mut fluid,
            dt,
            ParticleView {
                position: &pos,
                velocity: &zero,
                angular_velocity: &zero,
                radius: &[4.5e-4],
            },
        )
        .unwrap();
    }
    let d = ib.diagnostics[0];
    assert!(d.force[1] > 0.0, "{d:?}");
    assert!(
        d.force[0].abs() < 1e-4 * d.force[1] && d.force[2].abs() < 1e-4 * d.force[1],
        "{d:?}"
    );
    assert!(
        d.torque
            .iter()
            .all(|t| t.abs() < 1e-2 * d.force[1] * 4.5e-4),
        "{d:?}"
    );
    // Pressure part along the flow, of the order of a third of the total (Stokes: 1/3).
    assert!(
        d.pressure_force[1] > 0.1 * d.force[1] && d.pressure_force[1] < 0.6 * d.force[1],
        "{d:?}"
    );
}

#[test]
fn isolated_sphere_periodic_sides_match_slip_walls() {
    // A sphere on the axis of a square box: the mid-planes between periodic images are
    // mirror planes, so periodic sides give the slip-walled flow (the full tier uses
    // periodic sides for the FFT pressure solve).
    use proppant_validation::benchmarks::ib_drag_verification::{
        run_isolated_with, IsolatedSetup, ISOLATED_FULL,
    };
    use proppant_validation::setups::resolved_scene::Lateral;
    let small = IsolatedSetup {
        width: 4.0,
        upstream: 2.0,
        downstream: 3.0,
        flow_throughs: 0.08,
        window: 5,
        ..ISOLATED_FULL
    };
    let periodic = run_isolated_with(
        IsolatedSetup {
            lateral: Lateral::Periodic,
            ..small
        },
        &mut |_, _, _| {},
    )
    .unwrap();
    let slip = run_isolated_with(
        IsolatedSetup {
            lateral: Lateral::Slip,
            ..small
        },
        &mut |_, _, _| {},
    )
    .unwrap();
    assert!(periodic.steps >= 10, "{periodic:?}");
    assert_eq!(periodic.steps, slip.steps);
    assert!(
        ((periodic.cd - slip.cd) / slip.cd).abs() < 1e-9,
        "periodic {periodic:?} vs slip {slip:?}"
    );
}

/// The wake-drag box: with both spheres on the axis, periodic sides (the benchmark's, for
/// the FFT pressure solve) give the slip-walled flow.
#[test]
fn tandem_periodic_sides_match_slip_walls() {
    use proppant_validation::benchmarks::wake_drag::drags_with;
    use proppant_validation::setups::resolved_scene::Lateral;
    use proppant_validation::Tier;
    let run = |lateral| drags_with(Tier::Quick, 8.0, Some(2.0), 1.0, lateral, 30).unwrap();
    let (periodic, slip) = (run(Lateral::Periodic), run(Lateral::Slip));
    assert_eq!(periodic.len(), 2);
    for (p, s) in periodic.iter().zip(&slip) {
        assert!(
            *s > 0.0 && ((p - s) / s).abs() < 1e-9,
            "periodic {periodic:?} vs slip {slip:?}"
        );
    }
}
