//! Integration tests of the 1-D fBm profile tools and the two dimension estimators
//! (seed section 4.4): the mean-over-cases bars of the `fractal-profile`
//! benchmark, which its per-case rows cannot express, plus properties.

use proppant::surface::{
    fbm_profile, psd_dimension, roughness_length_dimension, ProfileSpec, PsdOptions,
    RoughnessLengthOptions,
};
use proppant_validation::benchmarks::fractal_profile::{
    mean_and_peak_error_pct, measure, realisations, BAR_POINTS, PSD_MEAN_TOLERANCE_PCT,
    PSD_PEAK_TOLERANCE_PCT, RL_MEAN_TOLERANCE_PCT,
};
use proppant_validation::{NoProgress, Tier};
use proptest::prelude::*;

#[test]
fn fractal_profile_mean_bars_at_512_points() {
    let cases = measure(
        BAR_POINTS,
        realisations(Tier::Quick, BAR_POINTS),
        &NoProgress,
    )
    .unwrap();
    assert_eq!(cases.len(), 9);
    let psd: Vec<(f64, f64)> = cases.iter().map(|(d, p, _)| (*d, p.mean)).collect();
    let rl: Vec<(f64, f64)> = cases.iter().map(|(d, _, r)| (*d, r.mean)).collect();
    let (psd_mean, psd_peak) = mean_and_peak_error_pct(&psd);
    let (rl_mean, _) = mean_and_peak_error_pct(&rl);
    assert!(
        psd_mean < PSD_MEAN_TOLERANCE_PCT,
        "PSD mean error {psd_mean} %"
    );
    assert!(
        psd_peak < PSD_PEAK_TOLERANCE_PCT,
        "PSD peak error {psd_peak} %"
    );
    assert!(
        rl_mean < RL_MEAN_TOLERANCE_PCT,
        "roughness-length mean error {rl_mean} %"
    );
}

#[test]
fn estimators_do_not_depend_on_height_scale_or_spacing() {
    let z = fbm_profile(&ProfileSpec {
        points: 1024,
        dimension: 1.35,
        seed: 3,
    })
    .unwrap();
    let scaled: Vec<f64> = z.iter().map(|v| 2.5e-4 * v).collect();
    let a = psd_dimension(&z, 1e-4, &PsdOptions::default()).unwrap();
    let b = psd_dimension(&scaled, 3e-3, &PsdOptions::default()).unwrap();
    assert!((a.dimension - b.dimension).abs() < 1e-9, "{a:?} {b:?}");
    let o = RoughnessLengthOptions::default();
    let a = roughness_length_dimension(&z, 1e-4, &o).unwrap();
    let b = roughness_length_dimension(&scaled, 3e-3, &o).unwrap();
    assert!((a.dimension - b.dimension).abs() < 1e-9, "{a:?} {b:?}");
}

#[test]
fn white_noise_has_flat_psd_and_brownian_motion_slope_two() {
    // Independent checks of the estimators on processes not made by our generator:
    // white noise (beta = 0 => "D" = 2.5 by (5 - beta)/2) and its running sum,
    // Brownian motion (beta = 2, H = 0.5, D = 1.5).
    use rand::Rng;
    use rand_chacha::rand_core::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut psd_white, mut psd_bm, mut rl_bm) = (0.0, 0.0, 0.0);
    let n_real = 50;
    for _ in 0..n_real {
        let white: Vec<f64> = (0..4096).map(|_| rng.gen::<f64>() - 0.5).collect();
        let mut walk = white.clone();
        for j in 1..walk.len() {
            walk[j] += walk[j - 1];
        }
        psd_white += psd_dimension(&white, 1.0, &PsdOptions::default())
            .unwrap()
            .dimension;
        psd_bm += psd_dimension(&walk, 1.0, &PsdOptions::default())
            .unwrap()
            .dimension;
        rl_bm += roughness_length_dimension(&walk, 1.0, &RoughnessLengthOptions::default())
            .unwrap()
            .dimension;
    }
    let n = n_real as f64;
    assert!((psd_white / n - 2.5).abs() < 0.02, "{}", psd_white / n);
    // The PSD of a discrete random walk is sigma^2 / (4 sin^2(pi f)), not ~ f^-2 near
    // Nyquist: the expected estimate is the slope of that exact spectrum over the same
    // fit band (one 4096-sample segment, bins 4 ..= 0.35 * 2048), computed independently here.
    let (x, y): (Vec<f64>, Vec<f64>) = (4..=716)
        .map(|m| {
            let f = m as f64 / 4096.0;
            (
                f.ln(),
                -(4.0 * (std::f64::consts::PI * f).sin().powi(2)).ln(),
            )
        })
        .unzip();
    let slope = proppant::analysis::linear_fit(&x, &y).unwrap().slope;
    let expected_bm = 0.5 * (5.0 + slope);
    assert!(
        (psd_bm / n - expected_bm).abs() < 0.02,
        "{} vs {expected_bm}",
        psd_bm / n
    );
    assert!((rl_bm / n - 1.5).abs() < 0.03, "{}", rl_bm / n);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn profiles_are_reproducible_zero_mean_unit_rms(seed in 0u64..u64::MAX, d in 1.05f64..1.95, k in 3usize..10) {
        let spec = ProfileSpec { points: 1 << k, dimension: d, seed };
        let a = fbm_profile(&spec).unwrap();
        let b = fbm_profile(&spec).unwrap();
        prop_assert_eq!(&a, &b);
        let n = a.len() as f64;
        let mean = a.iter().sum::<f64>() / n;
        let rms = (a.iter().map(|z| z * z).sum::<f64>() / n).sqrt();
        prop_assert!(mean.abs() < 1e-12);
        prop_assert!((rms - 1.0).abs() < 1e-12);
    }

    #[test]
    fn estimators_never_panic_on_finite_input(v in proptest::collection::vec(-1e3f64..1e3, 8..300)) {
        let _ = psd_dimension(&v, 1.0, &PsdOptions::default());
        let _ = roughness_length_dimension(&v, 1.0, &RoughnessLengthOptions::default());
    }
}
