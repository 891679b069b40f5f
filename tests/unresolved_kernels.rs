//! Property tests of the unresolved-coupling kernels: total particle volume is
//! conserved by every void-fraction scheme (periodic wrap and domain edges
//! included), and forces distributed to the fluid balance the forces on the
//! particles (action = reaction) for both coupling models and every scheme.

#![allow(clippy::needless_range_loop)]

use proppant::correlations::sphere_volume;
use proppant::coupling::unresolved::forces::model_a_implicit_reaction;
use proppant::coupling::unresolved::{
    particle_force, CouplingDomain, CouplingModel, FluidAtParticle, FluidProperties,
    ParticleStencils, SuspensionDragLaw, VoidFractionScheme,
};
use proppant::fluid::Grid;
use proptest::prelude::*;

fn schemes() -> [VoidFractionScheme; 4] {
    [
        VoidFractionScheme::Centre,
        VoidFractionScheme::Divided,
        VoidFractionScheme::smoothed(),
        VoidFractionScheme::Smoothed {
            width_per_diameter: 2.5,
        },
    ]
}

/// A small grid (cells 0.3-1.5 mm) with random periodicity and particles of
/// radius 0.1-0.4 mm placed anywhere in it (also straddling the sides).
fn setup() -> impl Strategy<Value = (CouplingDomain, Vec<[f64; 3]>, Vec<f64>)> {
    (
        (2usize..7, 2usize..7, 2usize..7),
        0.3e-3f64..1.5e-3,
        prop::array::uniform3(any::<bool>()),
        1usize..25,
    )
        .prop_flat_map(|((nx, ny, nz), h, periodic, count)| {
            let grid = Grid::new(nx, ny, nz, h, [-1e-3, 0.5e-3, 0.0]).unwrap();
            let ext = grid.extent();
            let pos = prop::collection::vec(
                (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(move |(a, b, c)| {
                    [-1e-3 + a * ext[0], 0.5e-3 + b * ext[1], c * ext[2]]
                }),
                count,
            );
            let radii = prop::collection::vec(0.1e-3f64..0.4e-3, count);
            (Just(CouplingDomain::new(grid, periodic)), pos, radii)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn void_fraction_conserves_total_particle_volume((domain, pos, radii) in setup()) {
        let exact: f64 = radii.iter().map(|&r| sphere_volume(r)).sum();
        let mut alpha = vec![0.0; domain.grid.cells()];
        let mut st = ParticleStencils::new();
        for scheme in schemes() {
            st.build(&domain, &scheme, &pos, &radii).unwrap();
            st.void_fraction(&domain.grid, &radii, &mut alpha);
            let solid: f64 = alpha.iter().map(|a| (1.0 - a) * domain.grid.cell_volume()).sum();
            prop_assert!(((solid - exact) / exact).abs() < 1e-12, "{:?}: {} vs {}", scheme, solid, exact);
            for p in 0..pos.len() {
                let w: f64 = st.of(p).map(|(_, w)| w).sum();
                prop_assert!((w - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn coupling_forces_balance_the_fluid_momentum_source(
        (domain, pos, radii) in setup(),
        seed_u in prop::array::uniform3(-0.05f64..0.05),
        seed_v in prop::array::uniform3(-0.05f64..0.05),
    ) {
        let n = domain.grid.cells();
        // smooth synthetic cell fields: velocity, pressure gradient, viscous term
        let field = |scale: f64, phase: f64| -> Vec<f64> {
            (0..n).map(|c| scale * (1.0 + 0.5 * ((c as f64) * 0.37 + phase).sin())).collect()
        };
        let u = [field(seed_u[0], 0.0), field(seed_u[1], 1.0), field(seed_u[2], 2.0)];
        let gp = [field(120.0, 0.3), field(-40.0, 0.7), field(9810.0, 1.1)];
        let visc = [field(3.0, 0.2), field(-1.0, 0.9), field(2.0, 1.7)];
        let fluid = FluidProperties { density: 1000.0, viscosity: 3e-3, gravity: [0.0, 0.0, -9.81] };
        let mut alpha = vec![0.0; n];
        let mut st = ParticleStencils::new();
        let mut reactions = vec![[0.0; 3]; pos.len()];
        for scheme in schemes() {
            st.build(&domain, &scheme, &pos, &radii).unwrap();
            st.void_fraction(&domain.grid, &radii, &mut alpha);
            for model in [CouplingModel::ModelA, CouplingModel::ModelB] {
                for law in [SuspensionDragLaw::DiFelice, SuspensionDragLaw::KochHill] {
                    let mut on_particles = [0.0; 3];
                    for p in 0..pos.len() {
                        let at = FluidAtParticle {
                            velocity: st.interpolate_vector([&u[0], &u[1], &u[2]], p),
                            pressure_gradient: st.interpolate_vector([&gp[0], &gp[1], &gp[2]], p),
                            viscous_term: st.interpolate_vector([&visc[0], &visc[1], &visc[2]], p),
                            void_fraction: st.interpolate(&alpha, p),
                        };
                        let v = [seed_v[0] * (p as f64 + 1.0).sin(), seed_v[1], seed_v[2]];
                        let f = particle_force(model, law, &fluid, radii[p], v, &at);
                        reactions[p] = f.explicit_reaction;
                        for d in 0..3 { on_particles[d] += f.on_particle[d]; }
                    }
                    let mut source = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                    st.distribute(&domain.grid, &reactions, -1.0, &mut source);
                    let vc = domain.grid.cell_volume();
                    let mut on_fluid = [0.0; 3];
                    let mut scale = 0.0f64;
                    for c in 0..n {
                        let implicit = if model == CouplingModel::ModelA {
                            model_a_implicit_reaction(alpha[c], [gp[0][c], gp[1][c], gp[2][c]],
                                [visc[0][c], visc[1][c], visc[2][c]])
                        } else { [0.0; 3] };
                        for d in 0..3 {
                            // eq 3.18 rearranged: the fluid receives momentum_source + (1 - alpha_f)(grad p - div tau)
                            on_fluid[d] += (source[d][c] + implicit[d]) * vc;
                            scale = scale.max((implicit[d] * vc).abs()).max((source[d][c] * vc).abs());
                        }
                    }
                    for d in 0..3 {
                        scale = scale.max(on_particles[d].abs());
                        prop_assert!((on_particles[d] + on_fluid[d]).abs() <= 1e-12 * scale.max(1e-300) * (pos.len() as f64).max(1.0),
                            "{:?} {:?} {:?} axis {}: particles {} fluid {}", scheme, model, law, d, on_particles[d], on_fluid[d]);
                    }
                }
            }
        }
    }
}
