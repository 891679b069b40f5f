//! Conservation (issue 18): the fluid's kinetic-energy budget. In the decay of the 2-D
//! Taylor-Green vortex (the fluid-verification scene
//! validation/benchmarks/fluid_verification/taylor_green.toml, run through the scene driver
//! with its automatic step) the kinetic energy lost, E(0) - E(T), equals the viscous
//! dissipation integrated over the run, int_0^T mu sum |grad u|^2 h^3 dt, with grad u the
//! solver's own MAC differences (the 7-point Laplacian is minus their adjoint: in a
//! periodic box sum u . lap(u) h^3 = -sum |grad u|^2 h^3 exactly), integrated in time by
//! the trapezoidal rule over the steps.
//!
//! What is left is the time discretisation (the AB2 / Crank-Nicolson viscous step and the
//! AB2 advection) and the energy the central advection moves off the Taylor-Green mode,
//! both second order. The bound: the residual is at most the discretisation error of the
//! energy itself at that resolution, |E(T) - E_exact(T)| with E_exact = E(0) exp(-4 nu t)
//! (Taylor & Green 1937), and it shrinks at twice the resolution (observed order >= 1.5).
//! Measured: N = 32 (41 steps) residual -2.1e-5 E0 against an energy error 1.2e-3 E0;
//! N = 64 (81 steps) -6.0e-6 E0 against 2.9e-4 E0; order 1.83. An advection or viscous
//! scheme that dissipated (or produced) energy of its own would leave it in the residual.

use proppant::fluid::FluidSolver;
use proppant::scene::{build, Scene};
use std::f64::consts::PI;
use std::path::Path;

const TAYLOR_GREEN: &str =
    include_str!("../validation/benchmarks/fluid_verification/taylor_green.toml");

/// mu sum over the faces and the axes of ((u(f + e_a) - u(f)) / h)^2 h^3 [W], periodic.
fn viscous_dissipation(f: &FluidSolver) -> f64 {
    let g = f.grid();
    let cells = [g.nx as isize, g.ny as isize, g.nz as isize];
    let h = g.h;
    let mut sum = 0.0;
    for d in 0..3 {
        let field = &f.velocity()[d];
        let value = |l: [isize; 3]| -> f64 {
            let w = [0, 1, 2].map(|a| l[a].rem_euclid(cells[a]));
            field.data()[field.at(w[0], w[1], w[2])]
        };
        for c in field.interior_indices() {
            let l = field.logical(c);
            if l[d] == cells[d] {
                continue; // periodic duplicate of face 0
            }
            let u = field.data()[c];
            for a in 0..3 {
                let mut next = l;
                next[a] += 1;
                let du = value(next) - u;
                sum += du * du;
            }
        }
    }
    f.viscosity() * sum * h // (du / h)^2 h^3
}

/// (budget residual (E0 - E_T) - int D dt, energy error E_T - E_exact(T), E0 - E_T, steps),
/// the first two relative to E0, for the scene at `n` cells per period.
fn budget(n: usize) -> (f64, f64, f64, u64) {
    let h = 2.0 * PI / n as f64;
    let mut scene = Scene::from_toml_str(TAYLOR_GREEN, "taylor_green.toml").unwrap();
    scene.domain.size = [2.0 * PI, 2.0 * PI, h];
    scene.fluid.as_mut().unwrap().cell_size = h;
    let mut sim = build(&scene, Path::new("taylor_green.toml")).unwrap();
    let nu = {
        let f = sim.fluid().unwrap();
        f.viscosity() / f.density()
    };
    let e0 = sim.fluid().unwrap().kinetic_energy();
    let mut dissipated = 0.0;
    let mut d_prev = viscous_dissipation(sim.fluid().unwrap());
    let mut t_prev = sim.time();
    while sim.time() < scene.time.end * (1.0 - 1e-12) {
        sim.step().unwrap();
        let d = viscous_dissipation(sim.fluid().unwrap());
        let t = sim.time();
        // trapezoidal rule over the step
        dissipated += 0.5 * (d + d_prev) * (t - t_prev);
        (d_prev, t_prev) = (d, t);
    }
    let e = sim.fluid().unwrap().kinetic_energy();
    let exact = e0 * (-4.0 * nu * sim.time()).exp();
    let steps = sim.steps();
    (
        ((e0 - e) - dissipated) / e0,
        (e - exact) / e0,
        (e0 - e) / e0,
        steps,
    )
}

#[test]
fn taylor_green_energy_loss_equals_the_viscous_dissipation() {
    let (r32, err32, lost32, steps32) = budget(32);
    let (r64, err64, lost64, steps64) = budget(64);
    eprintln!(
        "measured: N = 32: residual {r32:.3e} E0 (energy error {err32:.3e}, lost {lost32:.4}, \
         {steps32} steps); N = 64: residual {r64:.3e} E0 (energy error {err64:.3e}, lost \
         {lost64:.4}, {steps64} steps); order {:.2}",
        (r32.abs() / r64.abs()).log2()
    );
    // not vacuous: the vortex lost most of its energy (1 - e^-1 = 0.63 of E0)
    assert!(lost32 > 0.5 && lost64 > 0.5);
    for (n, r, err) in [(32, r32, err32), (64, r64, err64)] {
        assert!(
            r.abs() <= err.abs(),
            "N = {n}: budget residual {r:.3e} E0 above the energy's discretisation error {err:.3e} E0"
        );
    }
    let order = (r32.abs() / r64.abs()).log2();
    assert!(
        order >= 1.5,
        "budget residual {r32:.3e} -> {r64:.3e} E0 at 2x resolution: order {order:.2} < 1.5"
    );
}
