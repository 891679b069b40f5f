//! Property tests of `proppant::analysis` against brute-force or exact answers.

use proppant::analysis::*;
use proppant::correlations::{
    terminal_settling, HinderedSettling, SettlingSphere, SingleSphereDrag,
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn distance(p: &[f64; 3], q: &[f64; 3]) -> f64 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

fn random_points(seed: u64, n: usize, extent: [f64; 3]) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            [
                rng.gen::<f64>() * extent[0],
                rng.gen::<f64>() * extent[1],
                rng.gen::<f64>() * extent[2],
            ]
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Cell-list nearest neighbours equal brute force, for boxes from cubes to thin slots.
    #[test]
    fn nearest_neighbours_equal_brute_force(seed in 0u64..1000, n in 2usize..300, thin in 1e-4f64..1.0) {
        let p = random_points(seed, n, [1.0, thin, 0.5]);
        let fast = nearest_neighbour_distances(&p).unwrap();
        for (i, d) in fast.iter().enumerate() {
            let slow = p.iter().enumerate().filter(|(j, _)| *j != i)
                .map(|(_, q)| distance(&p[i], q)).fold(f64::INFINITY, f64::min);
            prop_assert!((d - slow).abs() <= 1e-14, "{} vs {}", d, slow);
        }
    }

    /// Cell-list contact counts equal brute force for polydisperse spheres.
    #[test]
    fn contacts_equal_brute_force(seed in 0u64..1000, n in 1usize..200) {
        let p = random_points(seed, n, [1.0, 0.3, 1.0]);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 1);
        let radii: Vec<f64> = (0..n).map(|_| 0.02 + 0.06 * rng.gen::<f64>()).collect();
        let counts = count_contacts(&p, &radii, 1e-3).unwrap();
        let mut pairs = 0;
        for i in 0..n {
            for j in i + 1..n {
                if distance(&p[i], &p[j]) <= radii[i] + radii[j] + 1e-3 {
                    pairs += 1;
                }
            }
        }
        prop_assert_eq!(counts.pairs, pairs);
        prop_assert_eq!(counts.per_particle.iter().map(|&c| c as usize).sum::<usize>(), 2 * pairs);
    }

    /// The volume-fraction profile conserves the particle volume inside the binned range.
    #[test]
    fn concentration_profile_conserves_volume(seed in 0u64..1000, bins in 1usize..40) {
        let n = 150;
        let mut p = random_points(seed, n, [1.0, 1.0, 1.0]);
        for q in &mut p { q[2] = 0.1 + 0.8 * q[2]; } // keep spheres (r <= 0.1) inside [0, 1]
        let radii: Vec<f64> = (0..n).map(|i| 0.02 + 0.0005 * i as f64).collect();
        let b = Bins::new(2, 0.0, 1.0, bins).unwrap();
        let c = concentration_profile(&p, &radii, b, 1.0).unwrap();
        let binned: f64 = c.iter().map(|v| v * b.width()).sum();
        let total: f64 = radii.iter().map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).sum();
        prop_assert!((binned / total - 1.0).abs() < 1e-12, "{} vs {}", binned, total);
    }

    /// A least-squares quadratic recovers the coefficients of noise-free quadratic data
    /// (seed eq 5.5 form: particle count against distance along the fracture).
    #[test]
    fn quadratic_fit_recovers_coefficients(a in -50.0f64..50.0, b in -500.0f64..500.0, c in 0.0f64..5000.0) {
        let x: Vec<f64> = (0..25).map(|i| 0.04 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|x| a * x * x + b * x + c).collect();
        let fit = polynomial_fit(&x, &y, 2).unwrap();
        let scale = a.abs() + b.abs() + c.abs();
        for (got, want) in fit.coefficients.iter().zip([c, b, a]) {
            prop_assert!((got - want).abs() < 1e-9 * scale, "{:?}", fit.coefficients);
        }
    }
}

/// End to end with the correlations: a synthetic suspension whose particles all settle at the
/// Richardson-Zaki hindered velocity (plus lateral jitter) gives that velocity back as the
/// sludge-line rate of its top 0.5 %.
#[test]
fn synthetic_sludge_line_settles_at_the_hindered_rate() {
    let sphere = SettlingSphere::new(0.5e-3, 2600.0, 1000.0, 0.003);
    let single = terminal_settling(&sphere, SingleSphereDrag::DallaValle).unwrap();
    let hindered = single.velocity
        * HinderedSettling::RichardsonZaki
            .factor(0.2, single.reynolds)
            .unwrap();
    let start = random_points(3, 4000, [8e-3, 8e-3, 24e-3]);
    let times: Vec<f64> = (0..40).map(|i| 0.01 * i as f64).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let snapshots: Vec<Vec<[f64; 3]>> = times
        .iter()
        .map(|t| {
            start
                .iter()
                .map(|p| [p[0] + 1e-5 * rng.gen::<f64>(), p[1], p[2] - hindered * t])
                .collect()
        })
        .collect();
    let window = TimeWindow::last_fraction(&times, 0.75).unwrap();
    let rate =
        sludge_line_settling_rate_from_snapshots(&times, &snapshots, 2, 0.005, window).unwrap();
    assert!(
        (rate.settling_rate / hindered - 1.0).abs() < 1e-9,
        "{rate:?} vs {hindered}"
    );
    assert!(rate.fit.r_squared > 0.999_999);
}
