//! Issue 7, Done-when: a free resolved sphere (d = 0.5 mm, rho = 2600 kg/m^3, mu = 0.003 Pa s,
//! rho_f = 1000 kg/m^3) settling from rest at 10 cells per diameter reaches within 3 % of the
//! Clift-Grace-Weber terminal velocity, in a box large enough for the walls not to matter.
//!
//! Full size (ignored in the normal suite: 2.3 million cells x 2426 explicit steps, 64 min
//! on the loaded shared 2-core machine; run with `cargo test --release --test
//! resolved_free_settling -- --ignored free_sphere_reaches`): periodic 12 d x 12 d laterally
//! (blockage 0.55 %), 16 d vertically with zero net flux, 0.12 s from rest
//! (`free_settling::FULL_SIZE`).
//! MEASURED with the default quadratic forcing (2026-12-15, 2078 s on the shared machine):
//! PASSES by a small margin: v = 0.04347 m/s vs v_t(CGW) = 0.04471 m/s (-2.78 %, fell 9.1 d,
//! speed change over the last 10 % of the run 0.19 %); with the linear forcing (the default
//! before): v = 0.04347 m/s (-2.76 %, Re_p = 7.25, last-10 % change 0.12 %). With
//! W = 10 d it failed (-3.19 %): the lateral periodic images cost ~1.5 % at W = 10 d and
//! still ~1 % at 12 d; the box study is in `validation/benchmarks/ib_drag_verification/README.md`.

use proppant_validation::setups::free_settling::{run_free_settling, FreeSettlingSetup, FULL_SIZE};

#[test]
#[ignore]
fn free_sphere_reaches_the_clift_grace_weber_terminal_velocity_at_10_cells_per_diameter() {
    let run = run_free_settling(FULL_SIZE, &mut |f, v| {
        eprintln!("{:.0} %: {v:.5} m/s", 100.0 * f)
    })
    .unwrap();
    eprintln!("{run:?}");
    let error = (run.velocity - run.reference).abs() / run.reference;
    // Converged: the speed changed by less than 0.5 % over the last 10 % of the run.
    assert!(run.last_change.abs() < 5e-3, "{run:?}");
    assert!(
        error < 0.03,
        "v = {} vs v_t(CGW) = {}: {:.2} %",
        run.velocity,
        run.reference,
        100.0 * error
    );
}

/// The normal-suite version (seconds): the same free-sphere machinery (Newton's law with
/// the momentum-exchange force, internal-fluid term, buoyancy eq 3.34, moving coverage)
/// in the Stokes limit, where the box effect is known exactly: a free sphere settling in a
/// periodic cube of solid fraction 0.064 (box 2.0 d, 20 cells per side, d/h = 9.93)
/// settles at v_Stokes / K with K = 2.81 (Zick & Homsy 1982). Within 3 %.
/// (Measured with the default quadratic forcing: K = 2.833, +0.8 %; for the fixed array at
/// this resolution the linear forcing gave -1.0 % to +3.3 % depending on the sphere's
/// position within a cell; this sphere sits a quarter cell off a grid node.)
#[test]
fn free_sphere_in_a_periodic_array_settles_at_the_zick_homsy_velocity() {
    use proppant_validation::setups::free_settling::run_free_array;
    let run = run_free_array(0.064, 10.0, [0.25, 0.25, 0.25], 20_000).unwrap();
    eprintln!("{run:?}");
    assert!(run.converged && run.reynolds < 0.01, "{run:?}");
    let error = (run.k - 2.81).abs() / 2.81;
    assert!(
        error < 0.03,
        "K = {} vs 2.81 (Zick & Homsy): {:.2} %",
        run.k,
        100.0 * error
    );
}

/// Box study (ignored; not a pass/fail test): one free-settling run with the box given by
/// `PROPPANT_FREE_SETTLING="cells_per_diameter,lateral,height,duration"` (default
/// `FULL_SIZE`); prints the speed every 1/20 of the run and the result. The box-study table
/// in `validation/benchmarks/ib_drag_verification/README.md` was measured with it.
#[test]
#[ignore]
fn free_settling_box_study() {
    let setup = match std::env::var("PROPPANT_FREE_SETTLING") {
        Ok(spec) => {
            let v: Vec<f64> = spec
                .split(',')
                .map(|s| {
                    s.trim()
                        .parse()
                        .expect("PROPPANT_FREE_SETTLING: four numbers")
                })
                .collect();
            assert_eq!(v.len(), 4, "PROPPANT_FREE_SETTLING: four numbers");
            FreeSettlingSetup {
                cells_per_diameter: v[0],
                lateral: v[1],
                height: v[2],
                duration: v[3],
            }
        }
        Err(_) => FULL_SIZE,
    };
    let start = std::time::Instant::now();
    let run = run_free_settling(setup, &mut |f, speed| {
        eprintln!(
            "{:.0} %: {speed:.5} m/s ({:.0} s)",
            100.0 * f,
            start.elapsed().as_secs_f64()
        )
    })
    .unwrap();
    eprintln!(
        "{setup:?}: v = {:.5} m/s, v/v_t = {:.4} ({:+.2} %), last change {:.3} %, fell {:.1} d, {} cells, {} steps, {:.0} s",
        run.velocity,
        run.velocity / run.reference,
        100.0 * (run.velocity / run.reference - 1.0),
        100.0 * run.last_change,
        run.fall_diameters,
        run.cells,
        run.steps,
        start.elapsed().as_secs_f64()
    );
    eprintln!("{:?}", run.history);
}
