//! Every class of bad input the scene issue lists is an error naming the file, the
//! field, the value and the allowed range — never a panic: unknown keys, missing
//! required fields, wrong types, negative or zero sizes, volume fractions outside
//! (0, 0.74], d/a >= 1, walls outside the domain, a grid that does not divide the
//! domain. (Unreadable and malformed STL files: tests/scene_walls.rs.)

use proppant::scene::{build, Scene};
use std::path::Path;

const BASE: &str = include_str!("fixtures/bad_input_base.toml");

/// The error of `BASE` with `from` replaced by `to`, from parsing or building.
fn error_of(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from:?} is not in the base scene");
    let text = BASE.replacen(from, to, 1);
    match Scene::from_toml_str(&text, "bad.toml") {
        Err(e) => e.to_string(),
        Ok(s) => match build(&s, Path::new("bad.toml")) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{from:?} -> {to:?} was accepted"),
        },
    }
}

#[test]
fn the_base_scene_builds() {
    let s = Scene::from_toml_str(BASE, "base.toml").unwrap();
    let sim = build(&s, Path::new("base.toml")).unwrap();
    assert_eq!(sim.dem().unwrap().walls().len(), 3);
}

#[test]
fn each_bad_input_names_file_field_value_and_range() {
    // (from, to, what the message must contain besides the file name)
    let cases: &[(&str, &str, &[&str])] = &[
        // unknown key
        ("friction = 0.5", "friktion = 0.5", &["friktion"]),
        // missing required field
        ("[time]\nend = 0.01\n", "", &["time"]),
        ("density = 2600.0\n", "", &["density"]),
        // wrong type
        ("count = 10", "count = \"ten\"", &["count"]),
        ("diameter = 3e-4", "diameter = [3e-4]", &["diameter"]),
        // negative or zero sizes
        (
            "size = [4e-3, 2e-3, 4e-3]",
            "size = [4e-3, -2e-3, 4e-3]",
            &["domain.size[1]", "-0.002", "> 0"],
        ),
        ("diameter = 3e-4", "diameter = 0.0", &["particles[0].diameter", "> 0"]),
        (
            "rms_height = 7e-5",
            "rms_height = -7e-5",
            &["walls[0].rms_height", "-0.00007", "> 0"],
        ),
        (
            "element_size = 1e-4",
            "element_size = 0.0",
            &["walls[0].element_size", "> 0"],
        ),
        // volume fractions outside (0, 0.74]
        (
            "count = 10",
            "volume_fraction = 0.75",
            &["particles[0].volume_fraction", "0.75", "(0, 0.74]"],
        ),
        (
            "count = 10",
            "volume_fraction = 0.0",
            &["particles[0].volume_fraction", "(0, 0.74]"],
        ),
        // d/a >= 1
        (
            "diameter = 3e-4",
            "diameter = 8e-4",
            &["walls[0].aperture", "0.0008", "d/a < 1"],
        ),
        // walls outside the domain
        (
            "point = [0.0, 0.0, 0.0]",
            "point = [0.0, 0.0, -1e-3]",
            &["walls[1].point", "inside the domain"],
        ),
        (
            "aperture = 0.8e-3",
            "aperture = 2e-3",
            &["walls[0].aperture", "domain.size[1]"],
        ),
        // a particle region outside the domain
        (
            "max = [4e-3, 1.2e-3, 3.9e-3]",
            "max = [4e-3, 1.2e-3, 5e-3]",
            &["particles[0].region.max", "inside the domain"],
        ),
        // an element size that does not divide the domain (no fluid: surface samples)
        (
            "element_size = 1e-4",
            "element_size = 3e-4",
            &["walls[0].element_size", "even number >= 8"],
        ),
        // a fluid grid that does not divide the domain
        (
            "[time]",
            "[fluid]\ndensity = 1000.0\nviscosity = 1e-3\ncell_size = 3e-4\n[fluid.boundary]\nx_min = { type = \"periodic\" }\nx_max = { type = \"periodic\" }\ny_min = { type = \"no-slip\" }\ny_max = { type = \"no-slip\" }\nz_min = { type = \"no-slip\" }\nz_max = { type = \"outlet\" }\n[coupling]\ntype = \"unresolved\"\nmodel = \"A\"\ndrag = \"difelice\"\nvoid_fraction = \"divided\"\n[time]",
            &["fluid.cell_size", "0.0003", "divides every domain length"],
        ),
        // an unknown material
        (
            "material = \"sand\"\ndiameter",
            "material = \"clay\"\ndiameter",
            &["particles[0].material", "clay", "sand"],
        ),
    ];
    for (from, to, needles) in cases {
        let e = error_of(from, to);
        assert!(e.contains("bad.toml"), "{from:?} -> {to:?}: no file in {e}");
        for n in *needles {
            assert!(e.contains(n), "{from:?} -> {to:?}: no {n:?} in {e}");
        }
    }
}

/// `coupling.velocity_sampling`: optional (default `kernel`, the scheme's own weights),
/// `smoothed` selects the self-induced velocity correction, `cell` the centre cell's values
/// (CFDEM's interpolation off), anything else is an error naming the value and the allowed
/// ones.
#[test]
fn coupling_velocity_sampling_is_optional_and_checked() {
    use proppant::coupling::unresolved::VelocitySampling;
    use proppant::simulation::unresolved_settings;
    let coupling = "[fluid]\ndensity = 1000.0\nviscosity = 1e-3\ncell_size = 1e-4\n[fluid.boundary]\nx_min = { type = \"periodic\" }\nx_max = { type = \"periodic\" }\ny_min = { type = \"no-slip\" }\ny_max = { type = \"no-slip\" }\nz_min = { type = \"no-slip\" }\nz_max = { type = \"outlet\" }\n[coupling]\ntype = \"unresolved\"\nmodel = \"A\"\ndrag = \"difelice\"\nvoid_fraction = \"divided\"\n";
    let with = |extra: &str| BASE.replacen("[time]", &format!("{coupling}{extra}[time]"), 1);
    let sampling = |text: &str| {
        let s = Scene::from_toml_str(text, "s.toml").unwrap();
        unresolved_settings(&s).unwrap().velocity_sampling
    };
    assert_eq!(sampling(&with("")), VelocitySampling::Kernel);
    assert_eq!(
        sampling(&with("velocity_sampling = \"smoothed\"\n")),
        VelocitySampling::smoothed()
    );
    assert_eq!(
        sampling(&with("velocity_sampling = \"cell\"\n")),
        VelocitySampling::Cell
    );
    let e = Scene::from_toml_str(&with("velocity_sampling = \"nearest\"\n"), "bad.toml")
        .unwrap_err()
        .to_string();
    // serde names the `[coupling]` table, not the key, inside the tagged coupling enum
    // (as for `void_fraction`): the file, the table, the value and the allowed ones
    for n in [
        "bad.toml",
        "[coupling]",
        "`nearest`",
        "`kernel`, `smoothed`, `cell`",
    ] {
        assert!(e.contains(n), "no {n:?} in {e}");
    }
}

/// `coupling.forcing` of a resolved scene: optional (default `quadratic`), `linear` and
/// `volume-fraction` select the other IB impositions; anything else is an error naming the
/// value and the allowed ones.
#[test]
fn resolved_coupling_forcing_is_optional_and_checked() {
    use proppant::coupling::resolved::ForcingScheme;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/slot_conveyance_resolved.toml");
    let example = std::fs::read_to_string(&path).unwrap();
    let with = |line: &str| example.replacen("interval = 10", &format!("interval = 10\n{line}"), 1);
    let scheme = |text: &str| {
        let scene = Scene::from_toml_str(text, "s.toml").unwrap();
        let sim = build(&scene, &path).unwrap();
        sim.ib().unwrap().forcing
    };
    assert_eq!(scheme(&example), ForcingScheme::QuadraticInterpolated);
    assert_eq!(
        scheme(&with("forcing = \"linear\"")),
        ForcingScheme::Interpolated
    );
    assert_eq!(
        scheme(&with("forcing = \"volume-fraction\"")),
        ForcingScheme::VolumeFraction
    );
    let e = Scene::from_toml_str(&with("forcing = \"cubic\""), "bad.toml")
        .unwrap_err()
        .to_string();
    for n in ["bad.toml", "`cubic`", "`linear`", "`quadratic`"] {
        assert!(e.contains(n), "no {n:?} in {e}");
    }
}
