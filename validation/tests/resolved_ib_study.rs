//! Sub-cell position study of the IB drag (ignored; not a pass/fail test). Run with
//! `nice -n 15 cargo test --release --test resolved_ib_study -- --ignored --nocapture`.
//! Prints the Stokes-array K error against Zick & Homsy at c = 0.125 and 0.216 and the
//! wall-settling v_w/v_t error against Faxen at d/a = 0.4 for several sub-cell shifts of
//! the sphere centre, with the mean and spread (max - min) over the shifts; in brackets
//! each shift's error, (array) the largest |u| / U left inside the sphere after the last
//! step and the error of K taken with the superficial velocity at the end of the step
//! (after imposition and projection) instead of the target the forcing holds. `STUDY_ARRAY_ONLY=1` skips the wall rows. Shifts (cells): array 0, x/4,
//! x/2, (1,1,1)/4, (1,1,1)/2 from the box centre; wall (x, z) = 0, (1/4, 0), (1/2, 1/2)
//! from a grid node.

use proppant::coupling::resolved::ForcingScheme;
use proppant_validation::benchmarks::ib_drag_verification::{array_references, run_array_at};
use proppant_validation::benchmarks::wall_settling::{
    stokes_ratio, StokesSetup, IMAGE_FREE_ASPECT, LATERAL_OVER_GAP, STEADY_TOLERANCE,
};

/// (mean, spread = max - min, largest |error|) of per-cent errors.
fn stats(errors: &[f64]) -> (f64, f64, f64) {
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let lo = errors.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = errors.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    (
        mean,
        hi - lo,
        errors.iter().map(|e| e.abs()).fold(0.0, f64::max),
    )
}

#[test]
#[ignore]
fn ib_sub_cell_position_study() {
    let shifts: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [0.5, 0.0, 0.0],
        [0.25, 0.25, 0.25],
        [0.5, 0.5, 0.5],
    ];
    let refs = array_references();
    let only_array = std::env::var("STUDY_ARRAY_ONLY").is_ok();
    // (cells per diameter, step over the benchmark's): the three quick resolutions at the
    // benchmark's step, then 10 cells per diameter at 1/2 and 1/4 of it (time-step error).
    let cases = [
        (8.0, 1.0),
        (10.0, 1.0),
        (12.0, 1.0),
        (10.0, 0.5),
        (10.0, 0.25),
    ];
    let schemes = [
        ForcingScheme::Interpolated,
        ForcingScheme::QuadraticInterpolated,
    ];
    for (forcing, c) in schemes.iter().flat_map(|&f| [(f, 0.125), (f, 0.216)]) {
        let k_ref = refs.iter().find(|r| (r.0 - c).abs() < 1e-12).unwrap().1;
        for (n, dt_factor) in cases {
            let mut errors = Vec::new();
            let mut line = String::new();
            let start = std::time::Instant::now();
            for s in shifts {
                let run = run_array_at(c, n, 40_000, s, dt_factor, forcing).unwrap();
                let e = 100.0 * (run.k / k_ref - 1.0);
                errors.push(e);
                line += &format!(
                    " {e:+6.2}({}{:.0e}, end {:+.2})",
                    if run.converged { "" } else { "NC " },
                    run.interior_slip,
                    100.0 * (run.k / run.bulk_end_ratio / k_ref - 1.0)
                );
            }
            let (mean, spread, max_abs) = stats(&errors);
            println!(
                "{forcing:?} array c={c} N={n} dt x {dt_factor}: mean {mean:+.2} % spread {spread:.2} % max|e| {max_abs:.2} % \
                 [{line} ] {:.1} s",
                start.elapsed().as_secs_f64()
            );
        }
    }
    if only_array {
        return;
    }
    let faxen = 0.62879744;
    for (forcing, cells) in schemes.iter().flat_map(|&f| [(f, 8.0), (f, 8.8), (f, 9.6)]) {
        let mut errors = Vec::new();
        let mut line = String::new();
        let start = std::time::Instant::now();
        for off in [[0.0, 0.0], [0.25, 0.0], [0.5, 0.5]] {
            let run = stokes_ratio(StokesSetup {
                d_over_a: 0.4,
                cells,
                lateral_over_gap: LATERAL_OVER_GAP,
                aspect: IMAGE_FREE_ASPECT,
                half: true,
                node_offset: off,
                tolerance: STEADY_TOLERANCE,
                max_steps: 400_000,
                forcing,
            })
            .unwrap();
            let e = 100.0 * (run.ratio / faxen - 1.0);
            errors.push(e);
            line += &format!(" {e:+6.2}{}", if run.converged { "" } else { "(NC)" });
        }
        let (mean, spread, max_abs) = stats(&errors);
        println!(
            "{forcing:?} wall d/a=0.4 N={cells}: mean {mean:+.2} % spread {spread:.2} % max|e| {max_abs:.2} % \
             [{line} ] {:.1} s",
            start.elapsed().as_secs_f64()
        );
    }
}

/// One isolated-sphere row of the full tier (ignored): `PROPPANT_ISOLATED="re,cells"`
/// (default 54, 8) in the full-tier box (`ISOLATED_FULL`), with the linear forcing or,
/// if `PROPPANT_QUADRATIC` is set, the quadratic first-layer forcing; prints Cd against
/// the FEM.
#[test]
#[ignore]
fn isolated_sphere_study() {
    use proppant_validation::benchmarks::ib_drag_verification::{
        isolated_references, run_isolated_with, IsolatedSetup, ISOLATED_FULL,
    };
    let (reynolds, cells) = match std::env::var("PROPPANT_ISOLATED") {
        Ok(spec) => {
            let v: Vec<f64> = spec
                .split(',')
                .map(|s| s.trim().parse().expect("PROPPANT_ISOLATED: re,cells"))
                .collect();
            (v[0], v[1])
        }
        Err(_) => (54.0, 8.0),
    };
    let reference = isolated_references()
        .into_iter()
        .find(|r| (r.0 - reynolds).abs() < 1e-9)
        .expect("a Reynolds number of the FEM table")
        .1;
    let start = std::time::Instant::now();
    let run = run_isolated_with(
        IsolatedSetup {
            reynolds,
            cells_per_diameter: cells,
            forcing: if std::env::var("PROPPANT_QUADRATIC").is_ok() {
                ForcingScheme::QuadraticInterpolated
            } else {
                ForcingScheme::Interpolated
            },
            ..ISOLATED_FULL
        },
        &mut |step, _, cd| eprintln!("step {step}: Cd = {cd:.4}"),
    )
    .unwrap();
    println!(
        "isolated Re={reynolds} N={cells} {:?}: Cd = {:.4} vs FEM {reference} ({:+.2} %), {} steps, \
         {}, last change {:.1e}, {:.0} s",
        if std::env::var("PROPPANT_QUADRATIC").is_ok() {
            ForcingScheme::QuadraticInterpolated
        } else {
            ForcingScheme::Interpolated
        },
        run.cd,
        100.0 * (run.cd / reference - 1.0),
        run.steps,
        if run.converged {
            "steady"
        } else {
            "NOT converged"
        },
        run.last_change,
        start.elapsed().as_secs_f64()
    );
}
