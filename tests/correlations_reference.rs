//! The closed forms of `proppant::correlations` against the independently computed (and,
//! for context, printed) tables in `reference-data/`.

use proppant::correlations::*;
use proppant::Error;

fn rel(value: f64, reference: f64) -> f64 {
    (value - reference).abs() / reference.abs()
}

fn table(name: &str) -> ReferenceTable {
    ReferenceTable::load_reference(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn drag_coefficients_match_the_computed_table() {
    // Printed with 6 significant figures: agreement to 1e-5 relative.
    let t = table("drag_single_sphere_Cd_computed.csv");
    assert!(t.header_text().contains("Dalla Valle"));
    let re = t.column("Re").unwrap();
    assert!(re.len() >= 16);
    for (column, law) in [
        ("Cd_DallaValle", SingleSphereDrag::DallaValle),
        (
            "Cd_SchillerNaumann_CFDEM",
            SingleSphereDrag::SchillerNaumann,
        ),
        ("Cd_Stokes", SingleSphereDrag::Stokes),
    ] {
        for (re, cd) in re.iter().zip(t.column(column).unwrap()) {
            let ours = law.drag_coefficient(*re).unwrap();
            assert!(
                rel(ours, cd) < 1e-5,
                "{column} at Re = {re}: {ours} vs {cd}"
            );
        }
    }
}

#[test]
fn clift_grace_weber_matches_the_computed_table() {
    // Cd_CGW printed with 5 decimals (values 0.95-27): agreement to 2e-5 relative.
    let t = table("isolated_sphere_cd_computed.csv");
    for (re, cd) in t
        .column("Re")
        .unwrap()
        .iter()
        .zip(t.column("Cd_CGW").unwrap())
    {
        let ours = clift_grace_weber_drag_coefficient(*re).unwrap();
        assert!(rel(ours, cd) < 2e-5, "Re = {re}: {ours} vs {cd}");
    }
}

#[test]
fn terminal_velocities_match_the_computed_table() {
    let t = table("terminal_velocity_single_sphere_computed.csv");
    let laws = t.text_column("Cd_law").unwrap();
    let d = t.column("d_m").unwrap();
    let rho_p = t.column("rho_p").unwrap();
    let rho_f = t.column("rho_f").unwrap();
    let nu = t.column("nu_m2_s").unwrap();
    let v_t = t.column("v_t_m_s").unwrap();
    let re_t = t.column("Re_t").unwrap();
    assert_eq!(t.len(), 6);
    for i in 0..t.len() {
        let law = SingleSphereDrag::from_name(&laws[i]).unwrap();
        let sphere = SettlingSphere {
            particle_diameter: d[i],
            particle_density: rho_p[i],
            fluid_density: rho_f[i],
            fluid_viscosity: nu[i] * rho_f[i],
            gravity: 9.81,
        };
        let ours = terminal_settling(&sphere, law).unwrap();
        // 6 significant figures printed.
        assert!(
            rel(ours.velocity, v_t[i]) < 1e-5,
            "row {i}: {ours:?} vs {}",
            v_t[i]
        );
        assert!(
            rel(ours.reynolds, re_t[i]) < 1e-5,
            "row {i}: {ours:?} vs {}",
            re_t[i]
        );
    }
}

#[test]
fn issue_example_dalla_valle_terminal_velocity() {
    // Issue 2: d = 0.5 mm, rho_s = 2600, rho_f = 1000, mu = 0.003 -> 0.04176 m/s, Re_p = 6.96 (0.1 %).
    let sphere = SettlingSphere::new(0.5e-3, 2600.0, 1000.0, 0.003);
    let t = terminal_settling(&sphere, SingleSphereDrag::DallaValle).unwrap();
    assert!(rel(t.velocity, 0.04176) < 1e-3, "{t:?}");
    assert!(rel(t.reynolds, 6.96) < 1e-3, "{t:?}");
    let re = particle_reynolds(1000.0, 0.5e-3, t.velocity, 0.003).unwrap();
    assert!(rel(re, t.reynolds) < 1e-12);
}

#[test]
fn hindered_settling_exponents_match_the_computed_table() {
    let t = table("hindered_settling_exponent_n_computed.csv");
    let re = t.column("Re_t").unwrap();
    for (column, exponent) in [
        (
            "n_RZ1954_dD0",
            richardson_zaki_exponent as fn(f64) -> proppant::Result<f64>,
        ),
        ("n_GarsideAlDibouni1977", garside_al_dibouni_exponent_1977),
        ("n_Rowe1987", rowe_exponent),
    ] {
        for (re, n) in re.iter().zip(t.column(column).unwrap()) {
            let ours = exponent(*re).unwrap();
            assert!(rel(ours, n) < 1e-5, "{column} at Re = {re}: {ours} vs {n}");
        }
    }
}

#[test]
fn richardson_zaki_correlation_against_its_printed_n0_table() {
    // Context check: the R&Z (1954) d/D -> 0 correlation against the n0 they printed in
    // Table VI (read off their Fig. 18). The correlation is their own fit of these points; it
    // stays within 5 % of every printed value (largest, ~4.4 %, at Re = 171).
    let t = table("rz1954_tableVI_VII_n0_vs_Re.csv");
    let re = t.column("Re").unwrap();
    let n0 = t.column_optional("n0_printed").unwrap();
    let mut compared = 0;
    for (re, n0) in re.iter().zip(n0) {
        if let Some(n0) = n0 {
            let ours = richardson_zaki_exponent(*re).unwrap();
            assert!(rel(ours, n0) < 0.05, "Re = {re}: {ours} vs printed {n0}");
            compared += 1;
        }
    }
    assert!(compared >= 15, "{compared}");
}

#[test]
fn faxen_series_matches_the_computed_table() {
    let t = table("faxen_midplane_series_computed.csv");
    let l = t.column("d_over_gap").unwrap();
    let ratio = t.column("vw_over_vt").unwrap();
    let resistance = t.column("F_over_6pi_mu_a_U").unwrap();
    for i in 0..t.len() {
        let ours = faxen_midplane_factor(l[i]).unwrap();
        assert!(
            (ours - ratio[i]).abs() < 1e-6,
            "L = {}: {ours} vs {}",
            l[i],
            ratio[i]
        );
        assert!(rel(1.0 / ours, resistance[i]) < 2e-6);
    }
}

#[test]
fn limits() {
    // Stokes regime: every finite-Re law except Dalla Valle tends to the closed form.
    let fine = SettlingSphere::new(5e-6, 2650.0, 1000.0, 1e-3);
    let stokes = stokes_terminal_velocity(&fine).unwrap();
    let sn = terminal_velocity(&fine, SingleSphereDrag::SchillerNaumann).unwrap();
    assert!(rel(sn, stokes) < 1e-3);
    // C -> 0 and d/a -> 0: no attenuation.
    for law in HinderedSettling::ALL {
        assert!(
            (law.factor(1e-9, 10.0).unwrap() - 1.0).abs() < 1e-8,
            "{law:?}"
        );
    }
    for re in [0.1, 10.0, 1000.0] {
        assert!((novotny_wall_factor(1e-9, re).unwrap() - 1.0).abs() < 1e-8);
    }
    assert!((faxen_midplane_factor(1e-9).unwrap() - 1.0).abs() < 1e-8);
    // d/a -> 0: eq 7.5 tends to 1 - Theta^Psi (not exactly 1): RMS/d = 1, D = 2.5 gives
    // Theta = 1 - exp(-0.5^0.76/1.5), Psi = 1/0.25 + 10 = 14, so 1 - f_r ~ 1.5e-7.
    let theta = 1.0 - (-(0.5f64.powf(0.76)) / 1.5).exp();
    let f = rough_fracture_factor(0.5e-3, 2.5, 0.5e-3, 1e6).unwrap();
    assert!(
        (f.attenuation() - (1.0 - theta.powi(14))).abs() < 1e-12,
        "{f:?}"
    );
    assert!(1.0 - f.attenuation() < 1e-6);
}

#[test]
fn refusals_name_the_field() {
    let check = |err: Error, field: &str| {
        assert!(matches!(err, Error::InvalidInput { .. }), "{err}");
        assert!(err.to_string().contains(field), "{err} should name {field}");
    };
    let mut sphere = SettlingSphere::new(-0.5e-3, 2600.0, 1000.0, 0.003);
    check(
        terminal_velocity(&sphere, SingleSphereDrag::DallaValle).unwrap_err(),
        "particle_diameter",
    );
    sphere.particle_diameter = f64::NAN;
    check(
        terminal_velocity(&sphere, SingleSphereDrag::Stokes).unwrap_err(),
        "particle_diameter",
    );
    check(
        hindered_settling_factor(1.0, 4.65).unwrap_err(),
        "volumetric_concentration",
    );
    check(
        HinderedSettling::Novotny.factor(1.2, 1.0).unwrap_err(),
        "volumetric_concentration",
    );
    check(gadde_factor(-0.1).unwrap_err(), "volumetric_concentration");
    check(
        novotny_wall_factor(1.5, 1.0).unwrap_err(),
        "particle_diameter_to_aperture_ratio",
    );
    check(
        rough_fracture_factor(0.3e-3, 2.0, 0.5e-3, 1e-3).unwrap_err(),
        "surface_fractal_dimension",
    );
    check(
        hydraulic_aperture(1e-6, 0.1, 1e-3, 10.0).unwrap_err(),
        "pressure_gradient",
    );
    check(
        dalla_valle_drag_coefficient(0.0).unwrap_err(),
        "particle_reynolds_number",
    );
    check(
        relaxation_time(-1.0, 2650.0, 1e-3).unwrap_err(),
        "particle_diameter",
    );
}

#[test]
fn reference_files_for_other_benchmarks_are_present_with_headers() {
    for (file, column) in [
        ("difelice_chi_computed.csv", "chi"),
        ("kochhill_beetstra_F_computed.csv", "F0_CFDEM"),
        ("tandem_spheres_drag_ratio_Re54_computed.csv", "ratio_trail"),
        ("rebound_legendre_correlation_computed.csv", "e_over_emax"),
        ("rz1954_tableI_II_sedimentation_measured_n.csv", "slope_n"),
        ("rz1954_tableIII_IV_fluidisation_measured_n.csv", "slope_n"),
        ("hertz_mindlin_liggghts_example_computed.csv", "k_n_N_per_m"),
    ] {
        let t = table(file);
        assert!(!t.header.is_empty(), "{file} lost its source header");
        assert!(!t.is_empty(), "{file} has no rows");
        t.column_optional(column)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
    }
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The solved terminal state satisfies the force balance of eq 1.1 and is continuous
        /// in the Stokes limit, for every law over sand-like to bead-like spheres in water-like fluids.
        #[test]
        fn terminal_state_balances_gravity_and_drag(
            log_d in -5.0f64..-2.0,
            rho_s in 1100.0f64..8000.0,
            log_mu in -3.5f64..-1.0,
            law_index in 0usize..4,
        ) {
            let law = SingleSphereDrag::ALL[law_index];
            let sphere = SettlingSphere::new(10f64.powf(log_d), rho_s, 1000.0, 10f64.powf(log_mu));
            let t = terminal_settling(&sphere, law).unwrap();
            let v = terminal_velocity_for_drag_coefficient(&sphere, t.drag_coefficient).unwrap();
            prop_assert!(rel(v, t.velocity) < 1e-9, "{:?} {:?}", law, t);
            prop_assert!(rel(law.drag_coefficient(t.reynolds).unwrap(), t.drag_coefficient) < 1e-12);
        }

        /// Hindered settling factors lie in (0, 1] and fall with concentration.
        #[test]
        fn hindered_factors_fall_with_concentration(c in 0.0f64..0.59, dc in 1e-4f64..0.01, re in 0.0f64..400.0) {
            for law in HinderedSettling::ALL {
                let f = law.factor(c, re).unwrap();
                let g = law.factor(c + dc, re).unwrap();
                prop_assert!(f > 0.0 && f <= 1.0 && g < f, "{:?}: {} {}", law, f, g);
            }
        }
    }
}
