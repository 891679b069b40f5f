//! Integration and property tests of the rough walls (issue 3): Brown surfaces,
//! scaling, windows, matched/mismatched walls, the fluid mask, triangulation,
//! STL round trips and bad input.

use proppant::fluid::Grid;
use proppant::surface::stl;
use proppant::surface::{
    brown_surface, fracture_wall_meshes, psd_dimension, quantise, solid_cell_mask, surface_hurst,
    Fracture, HeightField, PsdOptions, StlFormat, SurfaceSpec, WallPlacement,
};
use proptest::prelude::*;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// Radially averaged 2-D PSD |F(q)|^2 of a field (independent forward FFT), in
/// integer radius bins; returns the log-log slope over radii [r_lo, r_hi].
fn radial_psd_slope(f: &HeightField, r_lo: usize, r_hi: usize) -> (f64, Vec<f64>) {
    let (nx, ny) = (f.nx, f.ny);
    let mut data: Vec<Complex<f64>> = f.heights.iter().map(|&z| Complex::new(z, 0.0)).collect();
    let mut planner = FftPlanner::<f64>::new();
    let fx = planner.plan_fft_forward(nx);
    for row in data.chunks_mut(nx) {
        fx.process(row);
    }
    let fy = planner.plan_fft_forward(ny);
    let mut col = vec![Complex::new(0.0, 0.0); ny];
    for i in 0..nx {
        for j in 0..ny {
            col[j] = data[i + nx * j];
        }
        fy.process(&mut col);
        for j in 0..ny {
            data[i + nx * j] = col[j];
        }
    }
    let nbins = nx.min(ny) / 2 + 1;
    let (mut sum, mut count) = (vec![0.0; nbins], vec![0usize; nbins]);
    for j in 0..ny {
        let ky = if j <= ny / 2 {
            j as f64
        } else {
            j as f64 - ny as f64
        };
        for i in 0..nx {
            let kx = if i <= nx / 2 {
                i as f64
            } else {
                i as f64 - nx as f64
            };
            let r = (kx * kx + ky * ky).sqrt().round() as usize;
            if r < nbins {
                sum[r] += data[i + nx * j].norm_sqr();
                count[r] += 1;
            }
        }
    }
    let psd: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| s / c.max(1) as f64)
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = (r_lo..=r_hi)
        .map(|r| ((r as f64).ln(), psd[r].ln()))
        .unzip();
    (proppant::analysis::linear_fit(&x, &y).unwrap().slope, psd)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn rms_after_scaling_meets_target(seed in any::<u64>(), d in 2.02f64..2.98, rms in 1e-6f64..1e-2, target in 1e-7f64..1e-1) {
        let mut f = brown_surface(&SurfaceSpec::isotropic(32, 1e-4, d, rms, seed)).unwrap();
        prop_assert!((f.rms() - rms).abs() <= 1e-12 * rms);
        f.scale_to_rms(target).unwrap();
        prop_assert!((f.rms() - target).abs() <= 1e-12 * target);
        // and after cutting a window and rescaling it
        let mut w = f.window(3e-4, 5e-4, 2e-3, 1.5e-3).unwrap();
        w.scale_to_rms(target).unwrap();
        prop_assert!((w.rms() - target).abs() <= 1e-12 * target);
    }

    #[test]
    fn matched_walls_mean_aperture_is_exact(seed in any::<u64>(), d in 2.02f64..2.98, aperture in 1e-5f64..1e-2) {
        let spec = SurfaceSpec::isotropic(32, 1e-4, d, 2.5e-4, seed);
        let s = Fracture::matched_brown(&spec, aperture).unwrap().aperture_stats();
        prop_assert!((s.mean - aperture).abs() <= 1e-12 * aperture);
        prop_assert!((s.min - aperture).abs() <= 1e-12 * aperture);
        prop_assert_eq!(s.contact_fraction, 0.0);
        let m = Fracture::mismatched_brown(&spec, aperture, 8e-4, seed ^ 1).unwrap().aperture_stats();
        prop_assert!((m.mean - aperture).abs() <= 1e-12 * aperture);
    }

    #[test]
    fn same_seed_same_surface_bit_for_bit(seed in any::<u64>(), d in 2.02f64..2.98) {
        let spec = SurfaceSpec { dimension_y: Some(3.0 - 0.9 * (3.0 - d)), correlation_aspect: 2.0, rolloff_wavelength: Some(2e-3), ..SurfaceSpec::isotropic(48, 1e-4, d, 1e-4, seed) };
        let a = brown_surface(&spec).unwrap();
        let b = brown_surface(&spec).unwrap();
        prop_assert!(a.heights.iter().zip(&b.heights).all(|(x, y)| x.to_bits() == y.to_bits()));
    }

    #[test]
    fn radially_averaged_psd_slope_matches_prescribed(seed in any::<u64>(), d in 2.05f64..2.95) {
        let f = brown_surface(&SurfaceSpec::isotropic(128, 1e-4, d, 1e-4, seed)).unwrap();
        let (slope, _) = radial_psd_slope(&f, 2, 48);
        let expected = -(2.0 + 2.0 * surface_hurst(d)); // 2-D PSD ~ q^-(2+2H)
        prop_assert!((slope - expected).abs() < 0.05, "slope {} expected {}", slope, expected);
    }
}

#[test]
fn rolloff_flattens_and_cutoff_removes_the_spectrum() {
    let n = 128;
    let spacing = 1e-4;
    let base = SurfaceSpec::isotropic(n, spacing, 2.3, 1e-4, 9);
    // Roll-off at wavelength L/8: bins r <= 8 have the same amplitude.
    let rolled = brown_surface(&SurfaceSpec {
        rolloff_wavelength: Some(n as f64 * spacing / 8.0),
        ..base
    })
    .unwrap();
    let (_, psd) = radial_psd_slope(&rolled, 2, 40);
    for r in 1..8 {
        assert!(
            (psd[r] / psd[1] - 1.0).abs() < 0.05,
            "r = {r}: {}",
            psd[r] / psd[1]
        );
    }
    assert!(psd[20] < 0.1 * psd[1]);
    // Cutoff at wavelength L/16: nothing beyond radius 16.
    let cut = brown_surface(&SurfaceSpec {
        cutoff_wavelength: Some(n as f64 * spacing / 16.0),
        ..base
    })
    .unwrap();
    let (_, psd) = radial_psd_slope(&cut, 2, 40);
    let total: f64 = psd.iter().sum();
    let beyond: f64 = psd[18..].iter().sum();
    assert!(beyond < 1e-20 * total, "{beyond} vs {total}");
}

#[test]
fn anisotropy_changes_the_profiles_by_direction() {
    let n = 256;
    let mut column = vec![0.0; n];
    let measure = |f: &HeightField, column: &mut Vec<f64>| {
        let (mut rows, mut cols) = (0.0, 0.0);
        for k in 0..n {
            rows += psd_dimension(f.row(k), 1e-4, &PsdOptions::default())
                .unwrap()
                .dimension;
            f.column_into(k, column);
            cols += psd_dimension(column, 1e-4, &PsdOptions::default())
                .unwrap()
                .dimension;
        }
        (rows / n as f64, cols / n as f64)
    };
    // Hurst anisotropy: D = 2.2 along x, 2.4 along y; averaged over three seeds.
    // Profiles of a 256^2 surface read about 0.01-0.03 low (the band-limited sums
    // of the spectrum, see fractal-surface), and one seed's rows and columns
    // share their long waves, hence 0.06.
    let (mut dx, mut dy, mut ix, mut iy) = (0.0, 0.0, 0.0, 0.0);
    for seed in 0..3 {
        let spec = SurfaceSpec {
            dimension_y: Some(2.4),
            ..SurfaceSpec::isotropic(n, 1e-4, 2.2, 1e-4, seed)
        };
        let (a, b) = measure(&brown_surface(&spec).unwrap(), &mut column);
        dx += a / 3.0;
        dy += b / 3.0;
        let (a, b) = measure(
            &brown_surface(&SurfaceSpec {
                dimension_y: None,
                ..spec
            })
            .unwrap(),
            &mut column,
        );
        ix += a / 3.0;
        iy += b / 3.0;
    }
    assert!(
        (dx - 1.2).abs() < 0.06 && (dy - 1.4).abs() < 0.06,
        "rows {dx}, columns {dy}"
    );
    assert!(
        (ix - 1.2).abs() < 0.06 && (iy - 1.2).abs() < 0.06,
        "rows {ix}, columns {iy}"
    );
    let e = brown_surface(&SurfaceSpec {
        dimension_y: Some(2.6),
        ..SurfaceSpec::isotropic(32, 1e-4, 2.1, 1e-4, 0)
    });
    assert!(e.unwrap_err().to_string().contains("H_y / H_x"));
    let spec = SurfaceSpec::isotropic(n, 1e-4, 2.1, 1e-4, 4);
    // Correlation-length anisotropy: features 4x longer along y => gentler slopes along y.
    let stretched = brown_surface(&SurfaceSpec {
        dimension_y: None,
        correlation_aspect: 4.0,
        rolloff_wavelength: Some(4e-3),
        ..spec
    })
    .unwrap();
    let (mut gx, mut gy) = (0.0, 0.0);
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            gx += (stretched.at(i + 1, j) - stretched.at(i, j)).powi(2);
            gy += (stretched.at(i, j + 1) - stretched.at(i, j)).powi(2);
        }
    }
    assert!(gy < 0.5 * gx, "mean square slopes x {gx}, y {gy}");
}

#[test]
fn fluid_mask_counts_the_open_cells_of_each_column() {
    // Seed-like set-up: 0.1 mm elements on 50 um cells, walls across y.
    let spec = SurfaceSpec::isotropic(64, 5e-5, 2.25, 2.5e-4, 21);
    let fracture = Fracture::matched_brown(&spec, 1e-3).unwrap();
    let h = 5e-5;
    let grid = Grid::new(64, 80, 32, h, [0.0, -1e-3, 0.0]).unwrap();
    let placement = WallPlacement {
        normal_axis: 1,
        lower_datum: 0.0,
        origin: [0.0, 0.0],
    };
    let mask = solid_cell_mask(&fracture, 1e-4, &grid, &placement).unwrap();
    let lower = quantise(&fracture.lower, 1e-4).unwrap();
    let upper = quantise(&fracture.upper, 1e-4).unwrap();
    for (i, k) in [(0, 0), (13, 7), (63, 31), (40, 20)] {
        let open = (0..grid.ny).filter(|&j| !mask[grid.idx(i, j, k)]).count();
        let (lo, up) = (lower.at(i / 2, k / 2), upper.at(i / 2, k / 2));
        // Cell centres y_c = -1 mm + (j + 1/2) h inside [lo, up]:
        let expected = (0..grid.ny)
            .filter(|&j| {
                let y = -1e-3 + (j as f64 + 0.5) * h;
                y >= lo && y <= up
            })
            .count();
        assert_eq!(open, expected);
        // Matched walls: the open column is the aperture to within one cell.
        assert!((open as f64 * h - 1e-3).abs() <= h + 1e-12, "{open}");
    }
}

#[test]
fn stl_round_trip_of_both_walls() {
    let spec = SurfaceSpec::isotropic(32, 1e-4, 2.5, 2.5e-4, 8);
    let fracture = Fracture::mismatched_brown(&spec, 6e-4, 1e-3, 9).unwrap();
    let placement = WallPlacement {
        normal_axis: 1,
        lower_datum: 0.0,
        origin: [0.0, 0.0],
    };
    let (lower, upper) = fracture_wall_meshes(&fracture, 1e-4, &placement, 0.5, 2).unwrap();
    let dir = std::env::temp_dir().join(format!("proppant-stl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, mesh) in [("lower", &lower), ("upper", &upper)] {
        let tris = mesh.triangle_soup();
        assert!(tris.len() >= 2 * 32 * 32);
        let ascii = dir.join(format!("{name}.stl"));
        stl::save(&ascii, name, &tris, StlFormat::Ascii).unwrap();
        assert_eq!(stl::load(&ascii).unwrap(), tris);
        let binary = dir.join(format!("{name}-bin.stl"));
        stl::save(&binary, name, &tris, StlFormat::Binary).unwrap();
        let back = stl::load(&binary).unwrap();
        let expect: Vec<_> = tris
            .iter()
            .map(|t| t.map(|v| v.map(|c| c as f32 as f64)))
            .collect();
        assert_eq!(back, expect);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_refused_with_the_value_and_range() {
    let ok = SurfaceSpec::isotropic(32, 1e-4, 2.25, 2.5e-4, 1);
    let msg = |r: proppant::Result<HeightField>| r.unwrap_err().to_string();
    let e = msg(brown_surface(&SurfaceSpec {
        dimension: 3.2,
        ..ok
    }));
    assert!(e.contains("3.2") && e.contains("(2, 3)"), "{e}");
    let e = msg(brown_surface(&SurfaceSpec { rms: -1e-4, ..ok }));
    assert!(e.contains("RMS") && e.contains("-0.0001"), "{e}");
    let e = Fracture::matched_brown(&ok, 0.0).unwrap_err().to_string();
    assert!(e.contains("aperture") && e.contains("> 0"), "{e}");
    let f = brown_surface(&ok).unwrap();
    let e = f.window(0.0, 0.0, 10e-3, 4.5e-3).unwrap_err().to_string();
    assert!(
        e.contains("window") && e.contains("inside the surface"),
        "{e}"
    );
    let fr = Fracture::matched(f, 1e-3).unwrap();
    let grid = Grid::new(10, 10, 10, 3e-5, [0.0; 3]).unwrap();
    let p = WallPlacement {
        normal_axis: 1,
        lower_datum: 0.0,
        origin: [0.0, 0.0],
    };
    let e = solid_cell_mask(&fr, 1e-4, &grid, &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("grid.h") && e.contains("3e-5") || e.contains("0.00003"),
        "{e}"
    );
}
