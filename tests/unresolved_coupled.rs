//! Conservation tests of the coupled unresolved CFD-DEM step (issue 6):
//! action = reaction at every step for both models and every void-fraction scheme,
//! total momentum in a triply periodic box without gravity, and a neutrally buoyant
//! particle at rest in quiescent fluid staying at rest.

use proppant::coupling::unresolved::forces::model_a_implicit_reaction;
use proppant::coupling::unresolved::{
    CoupledSimulation, CouplingModel, CouplingSettings, DragExchange, SuspensionDragLaw,
    VelocitySampling, VoidFractionScheme,
};
use proppant::dem::{
    Boundary, DemParameters, DemSystem, Domain, Interaction, Material, MaterialTable, ParticleInit,
    TimeStep,
};
use proppant::fluid::{Boundaries, FluidSolver, Grid};

const R: f64 = 2.5e-4;

fn dem(domain: Domain, density: f64, gravity: [f64; 3]) -> DemSystem {
    let mat = Material::new(density, 5e6, 0.3).unwrap();
    let table = MaterialTable::single(mat, Interaction::new(0.5, 0.6, 0.0).unwrap());
    let params = DemParameters::default()
        .with_gravity(gravity)
        .with_time_step(TimeStep::Fixed(1e-6));
    DemSystem::new(table, domain, params).unwrap()
}

/// A triply periodic 4 x 4 x 4 box of 1 mm cells with six moving particles.
fn periodic_box(
    model: CouplingModel,
    scheme: VoidFractionScheme,
    velocity_sampling: VelocitySampling,
    gravity: [f64; 3],
) -> CoupledSimulation {
    let grid = Grid::new(4, 4, 4, 1e-3, [0.0; 3]).unwrap();
    let domain = Domain::new([0.0; 3], grid.extent(), [Boundary::Periodic; 3]).unwrap();
    let mut d = dem(domain, 2600.0, gravity);
    let starts = [
        ([0.6e-3, 0.7e-3, 0.8e-3], [0.03, -0.01, 0.02]),
        ([2.2e-3, 1.1e-3, 3.5e-3], [-0.02, 0.04, 0.0]),
        ([3.7e-3, 3.1e-3, 1.4e-3], [0.0, -0.03, -0.05]),
        ([1.5e-3, 2.9e-3, 2.2e-3], [0.01, 0.01, 0.01]),
        ([3.0e-3, 0.2e-3, 2.9e-3], [-0.04, 0.0, 0.03]),
        ([0.1e-3, 3.8e-3, 3.9e-3], [0.02, 0.02, -0.02]),
    ];
    for (x, v) in starts {
        d.add_particle(ParticleInit::at(x, R, 0).with_velocity(v))
            .unwrap();
    }
    let fluid = FluidSolver::new(grid, Boundaries::triply_periodic(), 1000.0, 3e-3).unwrap();
    let settings = CouplingSettings {
        model,
        drag: SuspensionDragLaw::DiFelice,
        scheme,
        dem_steps_per_cfd_step: 20,
        velocity_sampling,
        drag_exchange: DragExchange::Explicit,
    };
    CoupledSimulation::new(fluid, d, settings).unwrap()
}

/// The drag's own kernel and the filtered (smoothed) sampling of the self-induced
/// velocity correction.
fn samplings() -> [VelocitySampling; 2] {
    [VelocitySampling::Kernel, VelocitySampling::smoothed()]
}

fn schemes() -> [VoidFractionScheme; 3] {
    [
        VoidFractionScheme::Centre,
        VoidFractionScheme::Divided,
        VoidFractionScheme::smoothed(),
    ]
}

#[test]
fn coupling_forces_balance_the_momentum_source_every_step() {
    for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
        for (scheme, sampling) in schemes()
            .into_iter()
            .flat_map(|s| samplings().map(|v| (s, v)))
        {
            let mut sim = periodic_box(model, scheme, sampling, [0.0, 0.0, -9.81]);
            for step in 0..30 {
                sim.step().unwrap();
                let grid = *sim.fluid().grid();
                let vc = grid.cell_volume();
                let mut on_fluid = [0.0; 3];
                let mut scale: f64 = 0.0;
                for c in 0..grid.cells() {
                    let implicit = if model == CouplingModel::ModelA {
                        model_a_implicit_reaction(
                            sim.fluid().void_fraction()[c],
                            sim.fluid().pressure_gradient(c),
                            sim.fluid().viscous_term(c),
                        )
                    } else {
                        [0.0; 3]
                    };
                    for d in 0..3 {
                        let f = (sim.fluid().momentum_source()[d][c] + implicit[d]) * vc;
                        on_fluid[d] += f;
                        scale = scale.max(f.abs());
                    }
                }
                let on_particles = sim.coupling().total_particle_force;
                for d in 0..3 {
                    scale = scale.max(on_particles[d].abs());
                    assert!(
                        (on_particles[d] + on_fluid[d]).abs() <= 1e-12 * scale,
                        "{model:?} {scheme:?} {sampling:?} step {step} axis {d}: particles {} fluid {}",
                        on_particles[d],
                        on_fluid[d]
                    );
                }
            }
        }
    }
}

/// Total momentum (fluid, particles at the half step, impulses in flight: see
/// `CoupledSimulation::total_momentum`) over 1000 coupled steps, measured from the end of
/// the first step: the DEM computes its first forces inside its first step, after the
/// coupling has already replaced the held force, so the half kick owed at t = 0 is not yet
/// defined. Holds to round-off because the fluid's volume-averaged momentum update is
/// conservative (alpha_f-weighted, flux-form advection), its pressure increment and
/// viscous term are the ones the particles' held forces were sampled from (Model A, see
/// the fluid's `projection_gamma`), and the drag exchange is explicit.
#[test]
fn total_momentum_is_conserved_in_a_periodic_box() {
    for model in [CouplingModel::ModelB, CouplingModel::ModelA] {
        for sampling in samplings() {
            total_momentum_drift(model, sampling, 1e-10);
        }
    }
}

fn total_momentum_drift(model: CouplingModel, sampling: VelocitySampling, bar: f64) {
    let mut sim = periodic_box(model, VoidFractionScheme::Divided, sampling, [0.0; 3]);
    let particles0 = sim.dem().particles().linear_momentum();
    let scale = particles0.iter().map(|p| p.abs()).fold(0.0, f64::max);
    sim.step().unwrap();
    let p0 = sim.total_momentum();
    for _ in 0..1000 {
        sim.step().unwrap();
    }
    let p1 = sim.total_momentum();
    let fluid1 = sim.fluid_momentum();
    for d in 0..3 {
        assert!(
            (p1[d] - p0[d]).abs() <= bar * scale,
            "{model:?} {sampling:?} axis {d}: total {} -> {} (drift {:.3e} of the scale; fluid now {}, scale {scale})",
            p0[d],
            p1[d],
            (p1[d] - p0[d]).abs() / scale,
            fluid1[d]
        );
    }
    // the exchange did happen: the fluid now carries a good part of the momentum
    let moved = fluid1.iter().map(|p| p.abs()).fold(0.0, f64::max);
    assert!(
        moved > 0.01 * scale,
        "{model:?} {sampling:?}: fluid momentum {fluid1:?}"
    );
}

#[test]
fn neutrally_buoyant_particle_at_rest_stays_at_rest() {
    for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
        for (scheme, velocity_sampling) in schemes()
            .into_iter()
            .flat_map(|s| samplings().map(|v| (s, v)))
        {
            let grid = Grid::new(5, 5, 6, 1e-3, [0.0; 3]).unwrap();
            let domain = Domain::new([0.0; 3], grid.extent(), [Boundary::Open; 3]).unwrap();
            let mut d = dem(domain, 1000.0, [0.0, 0.0, -9.81]);
            d.add_particle(ParticleInit::at([2.3e-3, 2.6e-3, 3.1e-3], R, 0))
                .unwrap();
            let fluid = FluidSolver::new(grid, Boundaries::closed_box(), 1000.0, 3e-3).unwrap();
            let settings = CouplingSettings {
                model,
                drag: SuspensionDragLaw::DiFelice,
                scheme,
                dem_steps_per_cfd_step: 20,
                velocity_sampling,
                drag_exchange: DragExchange::Explicit,
            };
            let mut sim = CoupledSimulation::new(fluid, d, settings).unwrap();
            let weight = sim.dem().particles().mass[0] * 9.81;
            for _ in 0..50 {
                sim.step().unwrap();
                let f = sim.dem().particles().external_force[0];
                let net = [f[0], f[1], f[2] - weight];
                let v = sim.dem().particles().velocity[0];
                for c in 0..3 {
                    assert!(
                        net[c].abs() <= 1e-12 * weight,
                        "{model:?} {scheme:?} {velocity_sampling:?}: net force {net:?}"
                    );
                    assert!(v[c].abs() <= 1e-12, "{model:?} {scheme:?}: velocity {v:?}");
                }
            }
        }
    }
}

/// Particles removed by a DEM destroy boundary leave a closed fluid box (no-slip top and
/// bottom, as in the sludge line): their volume must not enter d(alpha_f)/dt, so the
/// alpha_f change the next CFD step sees sums to zero over the box (no spurious net sink
/// for the pressure equation to spread), also in the step after a removal.
#[test]
fn removed_particles_do_not_enter_d_alpha_dt() {
    for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
        let grid = Grid::new(3, 3, 4, 1e-3, [0.0; 3]).unwrap();
        let domain = Domain::new(
            [0.0; 3],
            grid.extent(),
            [Boundary::Periodic, Boundary::Periodic, Boundary::Destroy],
        )
        .unwrap();
        let mut d = dem(domain, 2600.0, [0.0, 0.0, -9.81]);
        for (x, vz) in [
            ([1.5e-3, 1.5e-3, 0.4e-3], -0.3),
            ([0.7e-3, 2.2e-3, 2.5e-3], -0.1),
        ] {
            d.add_particle(ParticleInit::at(x, R, 0).with_velocity([0.0, 0.0, vz]))
                .unwrap();
        }
        let fluid = FluidSolver::new(grid, Boundaries::channel_z_walls(), 1000.0, 3e-3).unwrap();
        let settings = CouplingSettings {
            model,
            drag: SuspensionDragLaw::DiFelice,
            scheme: VoidFractionScheme::Divided,
            dem_steps_per_cfd_step: 20,
            velocity_sampling: VelocitySampling::Kernel,
            drag_exchange: DragExchange::Explicit,
        };
        let mut sim = CoupledSimulation::new(fluid, d, settings).unwrap();
        let mut removed = false;
        for step in 0..200 {
            sim.step().unwrap();
            removed |= sim.dem().particles().len() < 2;
            let change: f64 = sim
                .fluid()
                .void_fraction()
                .iter()
                .zip(sim.fluid().void_fraction_previous())
                .map(|(a, b)| a - b)
                .sum();
            assert!(
                change.abs() < 1e-12,
                "{model:?} step {step}: sum of alpha_f changes {change:e} ({} particles)",
                sim.dem().particles().len()
            );
        }
        assert!(removed, "{model:?}: the fast particle was not removed");
    }
}
