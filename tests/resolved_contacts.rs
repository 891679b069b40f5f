//! Free resolved (IB) particles with DEM contacts: spheres settling in fluid onto a
//! plane wall and onto each other come to rest without penetrating.

use proppant::coupling::resolved::{dem_steps_per_fluid_step, step_with_dem, IbCoupling};
use proppant::dem::*;
use proppant::fluid::{Boundaries, FaceBc, FluidSolver, Grid, Numerics, ViscousScheme};

const D: f64 = 5.0e-4;
const R: f64 = 0.5 * D;
const G: [f64; 3] = [0.0, 0.0, -9.81];

/// Seed Table 4.5 fluid (mu = 0.003 Pa s, rho = 1000 kg/m^3) in a box periodic along x
/// and y, no-slip along z; 8 cells per diameter.
fn fluid(lateral: f64, height: f64) -> FluidSolver {
    let h = D / 8.0;
    let n = (lateral / h).round() as usize;
    let nz = (height / h).round() as usize;
    let grid = Grid::new(n, n, nz, h, [0.0; 3]).unwrap();
    let mut faces: [FaceBc; 6] = std::array::from_fn(|_| FaceBc::Periodic);
    faces[4] = FaceBc::NO_SLIP;
    faces[5] = FaceBc::NO_SLIP;
    let mut f = FluidSolver::new(grid, Boundaries { faces }, 1000.0, 0.003).unwrap();
    f.set_numerics(Numerics {
        viscous_scheme: ViscousScheme::Explicit,
        check_direct_solve: false,
        ..*f.numerics()
    })
    .unwrap();
    f
}

/// Seed Table 4.5 particles (rho = 2600, E = 5e6, nu = 0.3, e = 0.95, friction 0.6) and
/// the DEM box matching the fluid's (periodic x, y; plane walls at z = 0 and the top).
fn dem(fluid: &FluidSolver) -> DemSystem {
    let e = fluid.grid().extent();
    let table = MaterialTable::single(
        Material::new(2600.0, 5e6, 0.3).unwrap(),
        Interaction::new(0.95, 0.6, 0.0).unwrap(),
    );
    let domain = Domain::new(
        [0.0; 3],
        e,
        [Boundary::Periodic, Boundary::Periodic, Boundary::Open],
    )
    .unwrap();
    let params = DemParameters::default()
        .with_gravity(G)
        // A small Verlet skin: the periodic axes must be >= 3 (d + skin) long.
        .with_skin(Some(0.25 * R));
    let mut s = DemSystem::new(table, domain, params).unwrap();
    s.add_wall(Wall::new(
        WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap()),
        0,
    ))
    .unwrap();
    s.add_wall(Wall::new(
        WallShape::Plane(PlaneWall::new([0.0, 0.0, e[2]], [0.0, 0.0, -1.0]).unwrap()),
        0,
    ))
    .unwrap();
    s
}

fn speed(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Run the coupled system until `t_end`; returns the smallest wall gap and pair gap
/// (centre distance - d) seen at any step [m] and whether the pair touched.
fn run(
    fluid: &mut FluidSolver,
    ib: &mut IbCoupling,
    dem: &mut DemSystem,
    t_end: f64,
) -> (f64, f64, bool) {
    dem.check_time_step().unwrap();
    let interval = dem_steps_per_fluid_step(fluid, dem, 0.5, 0.95).unwrap();
    let dt = interval as f64 * dem.dt();
    let mut worst_wall: f64 = f64::INFINITY;
    let mut worst_pair: f64 = f64::INFINITY;
    let mut touched = false;
    let mut t = 0.0;
    while t < t_end {
        step_with_dem(fluid, ib, dem, interval).unwrap();
        t += dt;
        let p = &dem.particles().position;
        for x in p {
            worst_wall = worst_wall.min(x[2] - R);
        }
        if p.len() == 2 {
            let gap = (0..3)
                .map(|k| (p[1][k] - p[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
                - D;
            worst_pair = worst_pair.min(gap);
            touched |= gap < 0.01 * R;
        }
    }
    eprintln!(
        "{interval} DEM steps of {:.3e} s per IB step; end positions {:?}, velocities {:?}; \
         smallest wall gap {worst_wall:.3e} m, pair gap {worst_pair:.3e} m",
        dem.dt(),
        dem.particles().position,
        dem.particles().velocity
    );
    (worst_wall, worst_pair, touched)
}

/// A sphere released 1.2 d above the bottom wall settles onto it (Re_p up to ~4), comes to
/// rest (speed below 1 % of the terminal velocity, 0.045 m/s) resting on the wall, and at
/// no step overlaps it by more than 1 % of its radius.
#[test]
fn sphere_settles_onto_a_wall_and_comes_to_rest() {
    let lateral = 3.5 * D;
    let mut fluid = fluid(lateral, 3.5 * D);
    let mut dem = dem(&fluid);
    let centre = 0.5 * lateral;
    dem.add_particle(ParticleInit::at([centre, centre, 1.2 * D], R, 0))
        .unwrap();
    let mut ib = IbCoupling::new(&fluid);
    ib.gravity = G;
    let (worst_wall, _, _) = run(&mut fluid, &mut ib, &mut dem, 0.08);
    let p = dem.particles();
    assert!(worst_wall > -0.01 * R, "wall overlap {worst_wall:e} m");
    assert!(
        speed(p.velocity[0]) < 0.01 * 0.045,
        "still moving: {:?}",
        p.velocity[0]
    );
    assert!((p.position[0][2] - R).abs() < 0.01 * R, "{:?}", p.position);
}

/// A second sphere settling onto the shoulder of one resting on the wall (offset 0.35 d):
/// the particle-particle contact stops it without either overlapping the other or the
/// wall by more than 1 % of the radius.
#[test]
fn sphere_lands_on_another_without_penetrating() {
    let lateral = 4.0 * D;
    let mut fluid = fluid(lateral, 4.0 * D);
    let mut dem = dem(&fluid);
    let centre = 0.5 * lateral;
    dem.add_particle(ParticleInit::at([centre, centre, 1.001 * R], R, 0))
        .unwrap();
    dem.add_particle(ParticleInit::at([centre + 0.35 * D, centre, 2.3 * D], R, 0))
        .unwrap();
    let mut ib = IbCoupling::new(&fluid);
    ib.gravity = G;
    let (worst_wall, worst_pair, touched) = run(&mut fluid, &mut ib, &mut dem, 0.06);
    assert!(touched, "the upper sphere never reached the lower one");
    assert!(worst_wall > -0.01 * R, "wall overlap {worst_wall:e} m");
    assert!(worst_pair > -0.01 * R, "pair overlap {worst_pair:e} m");
    // The upper sphere is held above the wall by the lower one (it has not passed through).
    let p = &dem.particles().position;
    assert!(p[1][2] > p[0][2] + 0.5 * R, "{p:?}");
}

#[test]
fn refuses_a_dem_gravity_that_differs_from_the_couplings() {
    let mut fluid = fluid(4.0 * D, 3.0 * D);
    let mut dem = dem(&fluid);
    dem.add_particle(ParticleInit::at([1e-3, 1e-3, 0.75e-3], R, 0))
        .unwrap();
    let mut ib = IbCoupling::new(&fluid);
    // The coupling has no gravity: buoyancy would be missing.
    let err = step_with_dem(&mut fluid, &mut ib, &mut dem, 1)
        .unwrap_err()
        .to_string();
    assert!(err.contains("dem.gravity"), "{err}");
    ib.gravity = G;
    let err = step_with_dem(&mut fluid, &mut ib, &mut dem, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("dem_steps_per_fluid_step"), "{err}");
}
