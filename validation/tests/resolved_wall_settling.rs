//! Cheap properties of the `wall-settling` Stokes-limit machinery
//! (`validation/benchmarks/wall_settling/`), plus the box study (ignored; run with
//! `PROPPANT_WS="d_over_a,cells,Lx_over_a,aspect,half(0/1),tolerance,max_steps[,offset_x,offset_z]" cargo test
//! --release --test resolved_wall_settling -- --ignored --nocapture`; the default forcing, or the
//! linear one with `PROPPANT_WS_LINEAR` set).

use proppant::coupling::resolved::ForcingScheme;
use proppant_validation::benchmarks::wall_settling::{
    dipole_image_sum, stokes_ratio, StokesSetup, IMAGE_FREE_ASPECT,
};
use std::f64::consts::PI;

/// The zz image field of 2-D pressure dipoles on an Lx = 1, Lz = rho lattice at the origin,
/// summed directly row by row (rows along x first), each row to |j| = J plus its 1/j^2 tail.
fn direct_row_sum(rho: f64) -> f64 {
    let big_j = 20_000i64;
    let mut total = 0.0;
    for n in -12i64..=12 {
        let z = n as f64 * rho;
        let mut row = 0.0;
        for j in -big_j..=big_j {
            if n == 0 && j == 0 {
                continue;
            }
            let x = j as f64;
            let r2 = x * x + z * z;
            row += (z * z - x * x) / (r2 * r2) / (2.0 * PI);
        }
        // Tail |j| > J: -1 / (2 pi j^2) each, 2 x (1/J) in all.
        row -= 2.0 / (big_j as f64) / (2.0 * PI);
        total += row;
    }
    total
}

#[test]
fn dipole_image_sum_matches_a_direct_lattice_sum() {
    let square = direct_row_sum(1.0);
    assert!((square + 0.5).abs() < 1e-4, "square box: {square} vs -1/2");
    for rho in [1.0, 0.75, 0.6, IMAGE_FREE_ASPECT] {
        let direct = direct_row_sum(rho) / -0.5;
        let closed = dipole_image_sum(rho);
        assert!(
            (direct - closed).abs() < 2e-4,
            "rho = {rho}: direct {direct} vs closed form {closed}"
        );
    }
    assert!(dipole_image_sum(IMAGE_FREE_ASPECT).abs() < 1e-5);
}

fn setup(d_over_a: f64, half: bool) -> StokesSetup {
    StokesSetup {
        d_over_a,
        cells: 8.0,
        lateral_over_gap: 1.6,
        aspect: IMAGE_FREE_ASPECT,
        half,
        node_offset: [0.0; 2],
        tolerance: 1e-3,
        max_steps: 20_000,
        forcing: ForcingScheme::Interpolated,
    }
}

/// The half-gap mesh (slip plane at the mid-plane) gives the full-gap mesh's force.
#[test]
fn half_gap_mesh_matches_the_full_gap() {
    let mut full = setup(0.5, false);
    full.max_steps = 300;
    full.tolerance = 0.0;
    let half = StokesSetup { half: true, ..full };
    let (a, b) = (stokes_ratio(full).unwrap(), stokes_ratio(half).unwrap());
    assert_eq!((a.steps, a.d_over_a), (b.steps, b.d_over_a));
    assert!(
        ((a.ratio - b.ratio) / a.ratio).abs() < 1e-9,
        "full {a:?} vs half {b:?}"
    );
}

/// At a fixed resolution the drag grows (v_w/v_t falls) as the walls close in.
#[test]
fn drag_grows_with_confinement_at_fixed_resolution() {
    let ratios: Vec<f64> = [0.4, 0.5, 0.6]
        .iter()
        .map(|&r| {
            let run = stokes_ratio(setup(r, true)).unwrap();
            assert!(run.converged, "{run:?}");
            run.ratio
        })
        .collect();
    assert!(
        ratios.windows(2).all(|w| w[1] < w[0]) && ratios.iter().all(|&v| v > 0.3 && v < 1.0),
        "v_w/v_t at d/a = 0.4, 0.5, 0.6: {ratios:?}"
    );
}

#[test]
#[ignore]
fn wall_settling_box_study() {
    let spec =
        std::env::var("PROPPANT_WS").unwrap_or_else(|_| "0.4,8,3,0.5235217,1,1e-4,20000".into());
    let v: Vec<f64> = spec.split(',').map(|s| s.parse().unwrap()).collect();
    let setup = StokesSetup {
        d_over_a: v[0],
        cells: v[1],
        lateral_over_gap: v[2],
        aspect: v[3],
        half: v[4] != 0.0,
        tolerance: v[5],
        max_steps: v[6] as usize,
        node_offset: [*v.get(7).unwrap_or(&0.0), *v.get(8).unwrap_or(&0.0)],
        // The default forcing, or the linear one with PROPPANT_WS_LINEAR set.
        forcing: if std::env::var("PROPPANT_WS_LINEAR").is_ok() {
            ForcingScheme::Interpolated
        } else {
            ForcingScheme::default()
        },
    };
    let t = std::time::Instant::now();
    let out = stokes_ratio(setup).unwrap();
    eprintln!(
        "RESULT {spec} -> raw {:.5} ratio {:.5} | {out:?} in {:.1} s",
        out.raw,
        out.ratio,
        t.elapsed().as_secs_f64()
    );
}
