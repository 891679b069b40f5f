//! Conservation (issue 18): total momentum of the resolved (immersed-boundary) coupling with
//! free spheres in a triply periodic box, to round-off. No gravity (the scene's
//! `gravity = [0, 0, 0]`, so neither weight nor buoyancy nor a balancing pressure gradient
//! acts: the box has no external force at all).
//!
//! The conserved quantity. One coupled step n (seed 3.1.4, src/coupling/resolved/) imposes
//! the spheres' rigid motion on the faces they cover, giving the fluid the impulse J^n, and
//! gives each sphere F^n dt = -J^n + P^n - P^(n-1) (Kempe & Froehlich 2012), P the fluid's
//! momentum in the sphere's volume at the end of a step, on that step's coverage
//! (`IbCoupling::interior_momenta`), held over the DEM sub-steps. The fluid's own step
//! (flux-form central advection, the Laplacian) and its projection change its momentum
//! only by telescoping sums that vanish in a periodic box. So
//!
//!   Q = sum_faces rho_f u h^3 - sum_p P_p + sum_p (m_p v_p + F_p dt_dem / 2)
//!
//! is conserved: the fluid outside the spheres plus the spheres, whose velocity is taken at
//! the DEM's half step (velocity Verlet kicks by F dt/2 with the force of the end of the
//! last DEM step before its next drift; the leapfrog velocity v + F dt_dem / (2 m) changes by
//! exactly F dt per step: Hairer, Lubich & Wanner 2003, section I.1.4). As in
//! `CoupledSimulation::total_momentum`, it is measured from the end of the first coupled
//! step (before it the half kick owed at t = 0 is not defined).
//!
//! The density ratio is 2.5.

#![allow(clippy::needless_range_loop)] // particle and axis loops index several arrays

use proppant::scene::{build, Scene};
use proptest::prelude::*;
use std::path::Path;

const RADIUS: f64 = 5e-4;
const FLUID_DENSITY: f64 = 1000.0;

/// Three free spheres of 8 cells per diameter in a periodic box of 40 cells (5 mm; the
/// DEM's least periodic length is 3 (d + skin) = 4.5 mm), each with its own velocity.
fn scene(positions: &[[f64; 3]; 3], velocities: &[[f64; 3]; 3]) -> String {
    let mut groups = String::new();
    for (x, v) in positions.iter().zip(velocities) {
        groups.push_str(&format!(
            "\n[[particles]]\nmaterial = \"grain\"\ndiameter = {d:e}\nplacement = \"explicit\"\n\
             positions = [[{:e}, {:e}, {:e}]]\nvelocity = [{:e}, {:e}, {:e}]\n",
            x[0],
            x[1],
            x[2],
            v[0],
            v[1],
            v[2],
            d = 2.0 * RADIUS
        ));
    }
    format!(
        r#"
name = "resolved free spheres, periodic box"
gravity = [0.0, 0.0, 0.0]

[domain]
size = [5e-3, 5e-3, 5e-3]
particle_boundary = ["periodic", "periodic", "periodic"]

[fluid]
density = {FLUID_DENSITY:e}
viscosity = 1e-3
cell_size = 1.25e-4

[fluid.boundary]
x_min = {{ type = "periodic" }}
x_max = {{ type = "periodic" }}
y_min = {{ type = "periodic" }}
y_max = {{ type = "periodic" }}
z_min = {{ type = "periodic" }}
z_max = {{ type = "periodic" }}

# density ratio 2.5; soft, so that the DEM guard allows 1e-4 s steps
[[materials]]
name = "grain"
density = 2500.0
youngs_modulus = 1e3
poisson_ratio = 0.3
restitution = 0.5
friction = 0.3
{groups}
[coupling]
type = "resolved"
interval = 5

[time]
end = 1.0
# CFD step 5 x 1e-4 s = 5e-4 s: nu dt / h^2 = 0.032 (explicit viscous scheme)
dem_dt = 1e-4
"#
    )
}

/// Fluid momentum sum over the faces of rho_f u h^3 (the periodic duplicate face of each
/// axis counted once) [kg m/s].
fn fluid_momentum(sim: &proppant::simulation::Simulation) -> [f64; 3] {
    let f = sim.fluid().unwrap();
    let h = f.grid().h;
    let mass = f.density() * h * h * h;
    std::array::from_fn(|d| {
        let field = &f.velocity()[d];
        let n = field.n();
        field
            .interior_indices()
            .filter(|&c| field.logical(c)[d] != (n[d] - 1) as isize)
            .map(|c| field.data()[c])
            .sum::<f64>()
            * mass
    })
}

/// The conserved momentum Q of the module docs [kg m/s].
fn total_momentum(sim: &proppant::simulation::Simulation) -> [f64; 3] {
    let fluid = fluid_momentum(sim);
    let dem = sim.dem().unwrap();
    let p = dem.particles();
    let interior = sim.resolved().unwrap().ib().interior_momenta();
    let half = 0.5 * dem.dt();
    std::array::from_fn(|d| {
        let mut total = fluid[d];
        for i in 0..p.len() {
            let inside = interior[i].expect("measured at every step").linear[d];
            total += p.mass[i] * p.velocity[i][d] + half * p.force[i][d] - inside;
        }
        total
    })
}

/// Worst drift of the conserved momentum over `steps` coupled steps against the initial
/// sum m |v| of the spheres, the largest fluid momentum reached and the worst drift of the
/// naive sum (fluid faces plus m v, no internal-fluid or half-kick terms), same scale.
fn drift(
    positions: &[[f64; 3]; 3],
    velocities: &[[f64; 3]; 3],
    spins: &[[f64; 3]; 3],
    steps: usize,
) -> (f64, f64, f64) {
    let text = scene(positions, velocities);
    let scene = Scene::from_toml_str(&text, "resolved-momentum.toml").unwrap();
    let mut sim = build(&scene, Path::new("resolved-momentum.toml")).unwrap();
    sim.dem_mut().unwrap().particles_mut().angular_velocity = spins.to_vec();
    let scale: f64 = {
        let p = sim.dem().unwrap().particles();
        (0..p.len())
            .map(|i| {
                let v = p.velocity[i];
                p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
            })
            .sum()
    };
    sim.step().unwrap();
    let p0 = total_momentum(&sim);
    let naive = |sim: &proppant::simulation::Simulation| -> [f64; 3] {
        let f = fluid_momentum(sim);
        let p = sim.dem().unwrap().particles().linear_momentum();
        std::array::from_fn(|d| f[d] + p[d])
    };
    let n0 = naive(&sim);
    let (mut worst, mut fluid_max, mut naive_worst): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 1..steps {
        sim.step().unwrap();
        let p = total_momentum(&sim);
        let f = fluid_momentum(&sim);
        let n = naive(&sim);
        for d in 0..3 {
            worst = worst.max((p[d] - p0[d]).abs() / scale);
            naive_worst = naive_worst.max((n[d] - n0[d]).abs() / scale);
            fluid_max = fluid_max.max(f[d].abs() / scale);
        }
    }
    (worst, fluid_max, naive_worst)
}

/// Round-off bar on the drift against sum m |v|: measured at most 9e-15 over 7 cases
/// (40-60 coupled steps of 64 000 cells, one sphere on the periodic seam); the naive sum
/// without the internal-fluid term drifts by 0.11-0.21 of the scale, so a sphere force
/// missing that term, or an impulse not equal to the field change it made, would show
/// at that size.
const BAR: f64 = 1e-11;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2))]

    #[test]
    fn resolved_free_spheres_conserve_total_momentum(
        velocities in prop::array::uniform3(prop::array::uniform3(-0.03f64..0.03)),
        spins in prop::array::uniform3(prop::array::uniform3(-40.0f64..40.0)),
        offsets in prop::array::uniform3(prop::array::uniform3(0.0f64..1.25e-4)),
    ) {
        // one sphere straddles the periodic seam of every axis from the start
        let base = [[0.3e-3, 0.3e-3, 0.3e-3], [2.0e-3, 2.4e-3, 1.5e-3], [3.2e-3, 1.2e-3, 3.3e-3]];
        let positions: [[f64; 3]; 3] =
            std::array::from_fn(|k| std::array::from_fn(|d| base[k][d] + offsets[k][d]));
        let (worst, fluid, naive) = drift(&positions, &velocities, &spins, 40);
        eprintln!(
            "measured: drift {worst:.3e} of sum m|v|, fluid momentum up to {fluid:.3e}, \
             naive sum drift {naive:.3e}"
        );
        // not vacuous: the spheres gave the fluid a good part of their momentum, and the
        // sum without the internal-fluid and half-kick terms is not conserved
        prop_assert!(fluid > 0.05, "fluid momentum only {fluid:.3e} of the scale");
        prop_assert!(naive > 1e-4, "naive momentum drift only {naive:.3e}");
        prop_assert!(worst <= BAR, "total momentum drift {worst:.3e} of sum m |v|");
    }
}
