//! Conservation (issue 18): the energy budget of a coupled settling run (unresolved
//! coupling, Model B, Di Felice drag, smoothed void fraction; src/coupling/unresolved/):
//! three 0.5 mm grains released at rest in a closed box of quiescent fluid settle onto the
//! no-slip floor (a DEM plane, e = 0.051) and come to rest. Every term is computed from the
//! state between coupled steps (k - 1 -> k, CFD step dt; x, v the particles' centres and
//! velocities, F the coupling force held over the step's DEM sub-steps, u_s the fluid
//! velocity its drag sampled, alpha_c the cell void fractions, rho_f the fluid density):
//!
//! - gravity work W_g, on the particles sum m g . dx and on the fluid
//!   rho_f h^3 sum_c (g . x_c) d(alpha_c) (= dt rho_f g . sum alpha u h^3 through the
//!   discrete continuity div(alpha u) = -d(alpha)/dt of the projection): the potential
//!   energy released;
//! - kinetic energies: particles (translation and rotation), fluid 1/2 rho_f sum alpha_f u^2 h^3
//!   over the faces (the volume-averaged fluid's mass on a face is rho_f alpha_f h^3), and
//!   the elastic energy of the contacts (`DemSystem::elastic_energy`);
//! - viscous dissipation D_v = int -mu sum u . lap(u) h^3 dt over the free faces, with the
//!   solver's own 7-point Laplacian and its wall ghosts (Model B, eq 3.19:
//!   rho_f alpha du/dt = ... + mu lap u, the viscous power unweighted), trapezoidal in time;
//! - drag dissipation D_d = sum (F - F_b) . (u_s dt - dx), F_b = -rho_f V g the explicit
//!   buoyancy of Model B (eq 3.21): the drag's work on the particles is (F - F_b) . dx, its
//!   reaction's on the fluid -(F - F_b) . u_s dt (the reaction is spread with the kernel the
//!   drag sampled u_s with, and the faces take the mean of their cells' sources: exact
//!   adjoints);
//! - pressure work W_p = int sum_c p_c div(u)_c h^3 dt (trapezoidal) and the work of the
//!   buoyancy pair, W_b = sum F_b . (dx - u_s dt) (F_b on the particle at v, its reaction on
//!   the fluid at u_s): their hydrostatic parts cancel, the rest is the dynamic pressure's
//!   work on the phases' relative motion;
//! - contact dissipation D_c: the library keeps no record of it, so it is the DEM's own
//!   mechanical-energy balance over the steps in which a contact acts (elastic energy at
//!   either end, or a grain within 5 % of its radius of the floor or of another grain):
//!   sum m g . dx + F . dx - d(K_p + E_el), exact for the held force F (constant through the
//!   sub-steps). In the other steps the same quantity is the DEM's integration error, which
//!   is bounded on its own (`DEM_FREE_FLIGHT_BAR`).
//!
//! Budget: W_g = dK_p + dE_el + dK_f + D_c + D_v + D_d - W_p - W_b + R. The residual R is what
//! the fluid's discrete energy equation leaves (the AB2 advective form under volume
//! averaging, the pressure increment lagging the velocity by the step, the source applied a
//! step after it was sampled) and the free-flight DEM error; its bar is
//! `BUDGET_BAR` of W_g. The contact steps are the only place where the test's closure is by
//! construction; every other term is computed independently of the balance it closes.
//!
//! Measured (CFD step 2e-5 s, 12 500 steps, 3.4 s): W_g = 1.642e-8 J; dK_p 1.1e-7, dE_el
//! 5.1e-6, dK_f 1.4e-3, D_c 0.027, D_v 0.0019, D_d 0.827, W_p 0.388, W_b -0.531 of W_g;
//! R = -4.7e-6 W_g, of which the fluid's part -3.7e-7 W_g.
//!
//! Why Model B and the smoothed scheme: Model A's particle force adds -V grad p + V div tau
//! sampled with the kernel (eq 3.20) to the drag, and its fluid takes them back through
//! alpha_f, so the drag's share cannot be told from the held force without the coupling's
//! kernel-sampled grad p, which it does not expose. The divided scheme's alpha_f jumps when a
//! satellite point crosses a cell face; the projection answers within one step with a
//! pressure spike (to 5e3 Pa, the hydrostatic range being 8-74 Pa) and a one-step velocity
//! spike, whose work sampling between steps cannot integrate (measured: |W_p| ~ 180 W_g,
//! D_v 0.057 W_g against 0.0019 with the smoothed scheme).

#![allow(clippy::needless_range_loop)] // particle and axis loops index several arrays

use proppant::scene::{build, Scene};
use proppant::simulation::Simulation;
use std::f64::consts::PI;
use std::path::Path;

const G: [f64; 3] = [0.0, 0.0, -9.81];
const RADIUS: f64 = 2.5e-4;

/// The unresolved-rebound scene (validation/benchmarks/unresolved_rebound/scene.toml) with
/// three grains, Model B, and the box closed (slip sides and top, no-slip floor), so no
/// energy leaves through an outlet.
/// (DEM step 2e-6 s; the CFD step is `interval` of them.)
fn scene(interval: usize) -> String {
    format!(
        r#"
name = "coupled settling energy budget"
gravity = [0.0, 0.0, -9.81]

[domain]
size = [8.325e-3, 8.325e-3, 8.325e-3]
particle_boundary = ["reflect", "reflect", "reflect"]

[fluid]
density = 1000.0
viscosity = 0.003
cell_size = 1.665e-3

[fluid.boundary]
x_min = {{ type = "slip" }}
x_max = {{ type = "slip" }}
y_min = {{ type = "slip" }}
y_max = {{ type = "slip" }}
z_min = {{ type = "no-slip" }}
z_max = {{ type = "slip" }}

[[materials]]
name = "particle"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.051
friction = 0.6

[[particles]]
material = "particle"
diameter = 5e-4
placement = "explicit"
positions = [[4.1625e-3, 4.1625e-3, 4.75e-3], [2.9e-3, 5.3e-3, 3.6e-3], [5.6e-3, 3.1e-3, 6.1e-3]]

[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "particle"

[coupling]
type = "unresolved"
model = "B"
drag = "difelice"
void_fraction = "smoothed"
interval = {interval}

[time]
end = 0.25
dem_dt = 2e-6
"#
    )
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The fluid's instantaneous quantities: (kinetic energy 1/2 rho sum alpha_f u^2 h^3 [J],
/// viscous dissipation -mu sum u . lap(u) h^3 [W], pressure power sum p div(u) h^3 [W]).
fn fluid_terms(sim: &Simulation) -> (f64, f64, f64) {
    let f = sim.fluid().unwrap();
    let g = *f.grid();
    let h = g.h;
    let h3 = h * h * h;
    let free = f.face_masks().free();
    let (mut kinetic, mut lap_power) = (0.0, 0.0);
    for (d, free) in free.iter().enumerate() {
        let field = &f.velocity()[d];
        let alpha = f.alpha_face(d);
        let data = field.data();
        for c in field.interior_indices() {
            if !free[c] {
                continue; // wall faces (u = 0 on the walls of this closed box)
            }
            let l = field.logical(c);
            let u = data[c];
            // the 7-point Laplacian with the ghosts the solver filled (mirror at walls)
            let mut lap = 0.0;
            for a in 0..3 {
                let mut lo = l;
                lo[a] -= 1;
                let mut hi = l;
                hi[a] += 1;
                lap += data[field.at(lo[0], lo[1], lo[2])] + data[field.at(hi[0], hi[1], hi[2])]
                    - 2.0 * u;
            }
            lap /= h * h;
            kinetic += 0.5 * f.density() * alpha[c] * u * u * h3;
            lap_power += u * lap * h3;
        }
    }
    let mut pressure_power = 0.0;
    for k in 0..g.nz {
        for j in 0..g.ny {
            for i in 0..g.nx {
                let mut div = 0.0;
                for d in 0..3 {
                    let field = &f.velocity()[d];
                    let mut l = [i as isize, j as isize, k as isize];
                    let lo = field.data()[field.at(l[0], l[1], l[2])];
                    l[d] += 1;
                    div += field.data()[field.at(l[0], l[1], l[2])] - lo;
                }
                pressure_power += f.pressure()[g.idx(i, j, k)] * div / h * h3;
            }
        }
    }
    (kinetic, -f.viscosity() * lap_power, pressure_power)
}

/// Sum over cells of (g . x_c) alpha_c h^3 rho_f: minus the fluid's potential energy [J].
fn fluid_gravity_moment(sim: &Simulation) -> f64 {
    let f = sim.fluid().unwrap();
    let g = *f.grid();
    let mut s = 0.0;
    for k in 0..g.nz {
        for j in 0..g.ny {
            for i in 0..g.nx {
                let x = g.cell_centre(i, j, k);
                s += dot(G, x) * f.void_fraction()[g.idx(i, j, k)];
            }
        }
    }
    s * f.density() * g.cell_volume()
}

/// The budget's terms summed over the run [J].
#[derive(Debug, Default, Clone, Copy)]
struct Budget {
    gravity_particles: f64,
    gravity_fluid: f64,
    particle_kinetic: f64,
    elastic: f64,
    fluid_kinetic: f64,
    contact: f64,
    viscous: f64,
    drag: f64,
    pressure: f64,
    buoyancy_pair: f64,
    /// Sum of |DEM balance| over the steps without contact [J].
    free_flight_error: f64,
    /// The same, signed (it enters the residual R with this sign).
    free_flight_signed: f64,
    contact_steps: usize,
    steps: usize,
}

impl Budget {
    fn released(&self) -> f64 {
        self.gravity_particles + self.gravity_fluid
    }

    /// R = W_g - (dK_p + dE_el + dK_f + D_c + D_v + D_d - W_p - W_b).
    fn residual(&self) -> f64 {
        self.released()
            - (self.particle_kinetic
                + self.elastic
                + self.fluid_kinetic
                + self.contact
                + self.viscous
                + self.drag
                - self.pressure
                - self.buoyancy_pair)
    }

    /// The fluid's part of R: R less the free-flight DEM balance it contains.
    fn fluid_residual(&self) -> f64 {
        self.residual() - self.free_flight_signed
    }
}

fn run(interval: usize) -> Budget {
    let text = scene(interval);
    let scene = Scene::from_toml_str(&text, "settling-energy.toml").unwrap();
    let mut sim = build(&scene, Path::new("settling-energy.toml")).unwrap();
    let rho_f = sim.fluid().unwrap().density();
    let volume = 4.0 / 3.0 * PI * RADIUS.powi(3);
    let buoyancy: [f64; 3] = G.map(|g| -rho_f * volume * g);
    let mut b = Budget::default();
    let kinetic0 = sim.dem().unwrap().kinetic_energy();
    let elastic0 = sim.dem().unwrap().elastic_energy();
    let (fluid_k0, mut visc_prev, mut press_prev) = fluid_terms(&sim);
    let moment0 = fluid_gravity_moment(&sim);
    let mut moment_now = moment0;
    let touching = |sim: &Simulation| -> bool {
        let p = sim.dem().unwrap().particles();
        (0..p.len()).any(|i| {
            p.position[i][2] - p.radius[i] < 0.05 * p.radius[i]
                || (0..i).any(|j| {
                    let d: [f64; 3] = std::array::from_fn(|a| p.position[i][a] - p.position[j][a]);
                    dot(d, d).sqrt() - p.radius[i] - p.radius[j] < 0.05 * p.radius[i]
                })
        })
    };
    let t_end = scene.time.end;
    while sim.time() < t_end * (1.0 - 1e-9) {
        let dem = sim.dem().unwrap();
        let x0 = dem.particles().position.clone();
        let (k0, e0) = (dem.kinetic_energy(), dem.elastic_energy());
        let contact_before = e0 > 0.0 || touching(&sim);
        let dt = sim.dt();
        sim.step().unwrap();
        let dem = sim.dem().unwrap();
        let p = dem.particles();
        let (k1, e1) = (dem.kinetic_energy(), dem.elastic_energy());
        let sampled = sim.unresolved().unwrap().sampled_velocities();
        let (mut w_grav, mut w_ext, mut drag, mut pair) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..p.len() {
            let dx: [f64; 3] = std::array::from_fn(|a| p.position[i][a] - x0[i][a]);
            let f = p.external_force[i];
            let rel: [f64; 3] = std::array::from_fn(|a| sampled[i][a] * dt - dx[a]);
            w_grav += p.mass[i] * dot(G, dx);
            w_ext += dot(f, dx);
            let f_drag: [f64; 3] = std::array::from_fn(|a| f[a] - buoyancy[a]);
            drag += dot(f_drag, rel);
            pair -= dot(buoyancy, rel);
        }
        let dem_balance = w_grav + w_ext - (k1 - k0) - (e1 - e0);
        if contact_before || e1 > 0.0 || touching(&sim) {
            b.contact += dem_balance;
            b.contact_steps += 1;
        } else {
            b.free_flight_error += dem_balance.abs();
            b.free_flight_signed += dem_balance;
        }
        b.gravity_particles += w_grav;
        b.drag += drag;
        b.buoyancy_pair += pair;
        let (_, visc, press) = fluid_terms(&sim);
        b.viscous += 0.5 * (visc + visc_prev) * dt;
        b.pressure += 0.5 * (press + press_prev) * dt;
        (visc_prev, press_prev) = (visc, press);
        moment_now = fluid_gravity_moment(&sim);
        b.steps += 1;
    }
    b.gravity_fluid = moment_now - moment0;
    let dem = sim.dem().unwrap();
    b.particle_kinetic = dem.kinetic_energy() - kinetic0;
    b.elastic = dem.elastic_energy() - elastic0;
    b.fluid_kinetic = fluid_terms(&sim).0 - fluid_k0;
    b
}

/// Bar on |R| as a fraction of the released potential energy W_g: measured 4.7e-6 at the
/// scene's CFD step 2e-5 s (4.5e-6 at 1e-5 s: it is the DEM's part below, the fluid's part
/// is 2-4e-7); the terms it closes are 0.14-0.83 of W_g.
const BUDGET_BAR: f64 = 1e-4;
/// Bar on the fluid's part of R (R less the free-flight DEM balance), fraction of W_g:
/// measured -3.7e-7 (CFD step 2e-5 s) and -1.8e-7 (1e-5 s): first order in the CFD step,
/// as the explicit exchange (the reaction is applied one fluid step after it was sampled).
const FLUID_BAR: f64 = 1e-5;
/// Bar on the summed |DEM balance| of the steps without contact, as a fraction of W_g:
/// measured 4.3e-6 (the first half kick of each CFD step still uses the force held in the
/// step before, so F . dx misses (F_old - F_new) . v dt_dem / 2 per CFD step).
const DEM_FREE_FLIGHT_BAR: f64 = 1e-4;

#[test]
fn settling_run_energy_budget_closes() {
    let b = run(10);
    let w = b.released();
    eprintln!("measured: {b:#?}");
    eprintln!(
        "measured: released {w:.4e} J; shares: dK_p {:.3e} dE_el {:.3e} dK_f {:.3e} D_c {:.4} \
         D_v {:.4} D_d {:.4} W_p {:.4} W_b {:.4}; residual {:.3e} (fluid part {:.3e}); free-flight \
         DEM error {:.3e}",
        b.particle_kinetic / w,
        b.elastic / w,
        b.fluid_kinetic / w,
        b.contact / w,
        b.viscous / w,
        b.drag / w,
        b.pressure / w,
        b.buoyancy_pair / w,
        b.residual() / w,
        b.fluid_residual() / w,
        b.free_flight_error / w,
    );
    // the grains reached the floor and came to rest: the energy went into dissipation
    assert!(b.contact_steps > 0 && b.contact > 0.0, "{b:?}");
    assert!(b.particle_kinetic.abs() < 1e-3 * w, "{b:?}");
    assert!(
        b.free_flight_error <= DEM_FREE_FLIGHT_BAR * w,
        "DEM balance off contact {:.3e} of W_g",
        b.free_flight_error / w
    );
    assert!(
        b.fluid_residual().abs() <= FLUID_BAR * w,
        "fluid energy residual {:.3e} of the released {w:.3e} J",
        b.fluid_residual() / w
    );
    assert!(
        b.residual().abs() <= BUDGET_BAR * w,
        "energy budget residual {:.3e} of the released {w:.3e} J",
        b.residual() / w
    );
}
