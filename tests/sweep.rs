//! `proppant sweep`'s sweep files: full-grid and zipped expansion, replicas over the random
//! seeds, a derived value, and refusals (a bad sweep file, a bad value in one case) before
//! anything is written or run.

use proppant::sweep::Sweep;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A grain dropped on a plane (examples/rebound_drop.toml, shorter), plus a random group.
const BASE: &str = r#"
name = "drop"
[domain]
size = [8e-3, 8e-3, 8e-3]
[[materials]]
name = "sand"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.9
friction = 0.6
[[particles]]
material = "sand"
diameter = 5e-4
placement = "explicit"
positions = [[4e-3, 4e-3, 4.5e-3]]
[[particles]]
material = "sand"
diameter = 5e-4
placement = "random"
count = 4
seed = 10
region = { min = [1e-3, 1e-3, 1e-3], max = [7e-3, 7e-3, 3e-3] }
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "sand"
[time]
end = 0.01
[output]
vtk = false
"#;

fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("proppant-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("base.toml"), BASE).unwrap();
    dir
}

fn load(dir: &Path, sweep: &str) -> proppant::Result<Sweep> {
    let file = dir.join("sweep.toml");
    std::fs::write(&file, sweep).unwrap();
    Sweep::load(&file)
}

/// The case's scene as a TOML tree.
fn tree(text: &str) -> toml::Value {
    toml::from_str(text).unwrap()
}

fn at<'a>(t: &'a toml::Value, path: &[&str]) -> &'a toml::Value {
    let mut v = t;
    for p in path {
        v = match p.parse::<usize>() {
            Ok(i) => &v[i],
            Err(_) => &v[*p],
        };
    }
    v
}

#[test]
fn a_full_grid_varies_the_first_parameter_slowest_and_puts_values_in_names_and_scenes() {
    let dir = workdir("grid");
    let s = load(
        &dir,
        r#"
base = "base.toml"
[set]
"time.end" = 0.02
[set.output]
every = 500
[[parameters]]
name = "e"
path = "materials[0].restitution"
values = [0.5, 0.7, 0.9]
[[parameters]]
name = "h0"
path = "particles[0].positions[0][2]"
values = [3e-3, 4.5e-3]
"#,
    )
    .unwrap();
    assert_eq!(s.name(), "sweep");
    assert_eq!(s.columns(), ["e", "h0"]);
    let cases = s.cases();
    assert_eq!(cases.len(), 6);
    let expect = [
        (0.5, 3e-3),
        (0.5, 4.5e-3),
        (0.7, 3e-3),
        (0.7, 4.5e-3),
        (0.9, 3e-3),
        (0.9, 4.5e-3),
    ];
    for (k, (case, (e, h))) in cases.iter().zip(expect).enumerate() {
        assert_eq!(case.index(), k);
        let t = tree(case.scene_text());
        assert_eq!(
            at(&t, &["materials", "0", "restitution"]).as_float(),
            Some(e)
        );
        assert_eq!(
            at(&t, &["particles", "0", "positions", "0", "2"]).as_float(),
            Some(h)
        );
        // [set] reached every case, and the rest of the base is untouched
        assert_eq!(at(&t, &["time", "end"]).as_float(), Some(0.02));
        // a [set] table is merged into the scene's, not put in its place
        assert_eq!(at(&t, &["output", "every"]).as_integer(), Some(500));
        assert_eq!(at(&t, &["output", "vtk"]).as_bool(), Some(false));
        assert_eq!(at(&t, &["particles", "1", "seed"]).as_integer(), Some(10));
        assert_eq!(case.values(), [format!("{e}"), format!("{h}")]);
    }
    assert_eq!(cases[1].name(), "001_e=0.5_h0=0.0045");
    assert_eq!(cases[4].name(), "004_e=0.9_h0=0.003");
}

#[test]
fn zipped_lists_and_groups_move_together() {
    let dir = workdir("zip");
    let zip = r#"
base = "base.toml"
combine = "zip"
[[parameters]]
name = "e"
path = "materials[0].restitution"
values = [0.5, 0.7, 0.9]
[[parameters]]
name = "mu"
path = "materials[0].friction"
values = [0.1, 0.2, 0.3]
"#;
    let s = load(&dir, zip).unwrap();
    assert_eq!(s.cases().len(), 3);
    for (case, (e, mu)) in s.cases().iter().zip([(0.5, 0.1), (0.7, 0.2), (0.9, 0.3)]) {
        let t = tree(case.scene_text());
        assert_eq!(
            at(&t, &["materials", "0", "restitution"]).as_float(),
            Some(e)
        );
        assert_eq!(at(&t, &["materials", "0", "friction"]).as_float(), Some(mu));
    }
    // lists of different lengths cannot be zipped: refused naming the parameter
    let bad = zip.replace("[0.1, 0.2, 0.3]", "[0.1, 0.2]");
    let e = load(&dir, &bad).unwrap_err().to_string();
    assert!(
        e.contains("parameters[1].values") && e.contains("2 values") && e.contains("3 values"),
        "{e}"
    );
    // a group zips its members; the grid runs over the group and the other parameter
    let grouped = r#"
base = "base.toml"
[[parameters]]
name = "e"
path = "materials[0].restitution"
values = [0.5, 0.9]
group = "m"
[[parameters]]
name = "h0"
path = "particles[0].positions[0][2]"
values = [3e-3, 4e-3, 5e-3]
[[parameters]]
name = "mu"
path = "materials[0].friction"
values = [0.1, 0.3]
group = "m"
"#;
    let s = load(&dir, grouped).unwrap();
    assert_eq!(s.cases().len(), 6);
    let t = tree(s.cases()[3].scene_text());
    assert_eq!(
        at(&t, &["materials", "0", "restitution"]).as_float(),
        Some(0.9)
    );
    assert_eq!(
        at(&t, &["materials", "0", "friction"]).as_float(),
        Some(0.3)
    );
    assert_eq!(
        at(&t, &["particles", "0", "positions", "0", "2"]).as_float(),
        Some(3e-3)
    );
}

#[test]
fn replicas_vary_the_random_seeds_innermost() {
    let dir = workdir("replicas");
    let s = load(
        &dir,
        r#"
base = "base.toml"
[[parameters]]
name = "e"
path = "materials[0].restitution"
values = [0.5, 0.9]
[replicas]
count = 3
"#,
    )
    .unwrap();
    assert_eq!(s.cases().len(), 6);
    for (k, case) in s.cases().iter().enumerate() {
        let r = (k % 3) as i64;
        assert_eq!(case.replica(), Some(r as u64));
        assert!(case.name().ends_with(&format!("_r{r}")), "{}", case.name());
        let t = tree(case.scene_text());
        // the random group's seed is the base's plus the replica; the explicit group has none
        assert_eq!(
            at(&t, &["particles", "1", "seed"]).as_integer(),
            Some(10 + r)
        );
        assert!(t["particles"][0].get("seed").is_none());
    }
    // nothing random to vary: refused, naming replicas.seeds
    let explicit = BASE.replace("placement = \"random\"", "placement = \"lattice\"");
    std::fs::write(dir.join("base.toml"), explicit).unwrap();
    let e = load(&dir, "base = \"base.toml\"\n[replicas]\ncount = 2\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("replicas.seeds"), "{e}");
    // named seeds are varied even on a lattice group
    let s = load(
        &dir,
        "base = \"base.toml\"\n[replicas]\ncount = 2\nseeds = [\"particles[1].seed\"]\n",
    )
    .unwrap();
    let t = tree(s.cases()[1].scene_text());
    assert_eq!(at(&t, &["particles", "1", "seed"]).as_integer(), Some(11));
}

#[test]
fn a_derived_mean_velocity_gives_the_target_channel_reynolds_number() {
    let dir = workdir("derive");
    let channel = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rough_fracture_channel.toml"),
    )
    .unwrap();
    std::fs::write(dir.join("channel.toml"), channel).unwrap();
    let s = load(
        &dir,
        r#"
base = "channel.toml"
[[parameters]]
name = "Re"
path = "fluid.mean_velocity[0]"
derive = "channel-reynolds"
values = [5.0, 20.0]
"#,
    )
    .unwrap();
    assert_eq!(s.columns(), ["Re", "fluid.mean_velocity[0]"]);
    for (case, re) in s.cases().iter().zip([5.0, 20.0]) {
        let scene = proppant::scene::Scene::from_toml_str(case.scene_text(), "case").unwrap();
        let fl = scene.fluid.as_ref().unwrap();
        let a = proppant::scene::derived::aperture(&scene).unwrap();
        let u = scene.fluid.as_ref().unwrap().mean_velocity.unwrap()[0];
        // Re_|| = 2 rho_f u a / mu (seed eq 2.7)
        let back = 2.0 * fl.density * u * a / fl.viscosity;
        assert!((back / re - 1.0).abs() < 1e-12, "{back} vs {re}");
        assert_eq!(case.values()[0], format!("{re}"));
        assert_eq!(case.values()[1].parse::<f64>().unwrap(), u);
    }
    // without a fluid there is no Re_||: refused naming the case and the parameter
    let e = load(
        &dir,
        "base = \"base.toml\"\n[[parameters]]\nname = \"Re\"\npath = \"particles[0].positions[0][0]\"\nderive = \"channel-reynolds\"\nvalues = [5.0]\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("case 000_Re=5") && e.contains("[fluid]"), "{e}");
}

#[test]
fn bad_sweep_files_are_refused_naming_the_field() {
    let dir = workdir("bad-file");
    let cases: [(&str, &[&str]); 8] = [
        ("base = \"missing.toml\"\n", &["base", "missing.toml"]),
        ("base = \"base.toml\"\nbogus = 1\n", &["unknown field", "bogus"]),
        (
            "base = \"base.toml\"\n[[parameters]]\npath = \"materials[3].restitution\"\nvalues = [0.5]\n",
            &["parameters[0].path", "materials[3].restitution", "0..=0"],
        ),
        (
            "base = \"base.toml\"\n[[parameters]]\npath = \"materials[0].restitution\"\nvalues = []\n",
            &["parameters[0].values", "at least one value"],
        ),
        (
            "base = \"base.toml\"\n[[parameters]]\npath = \"materials..x\"\nvalues = [1]\n",
            &["parameters[0].path", "materials..x"],
        ),
        (
            "base = \"base.toml\"\n[[parameters]]\nname = \"status\"\npath = \"materials[0].friction\"\nvalues = [1]\n",
            &["parameters[0].name", "status"],
        ),
        (
            "base = \"base.toml\"\n[[parameters]]\npath = \"materials[0].friction\"\nvalues = [1]\n[[parameters]]\npath = \"materials[0].friction\"\nvalues = [2]\n",
            &["parameters[1]", "materials[0].friction"],
        ),
        (
            "base = \"base.toml\"\n[replicas]\ncount = 0\n",
            &["replicas.count", "0"],
        ),
    ];
    for (text, needles) in cases {
        let e = load(&dir, text).unwrap_err().to_string();
        for n in needles {
            assert!(e.contains(n), "{text}\n-> {e}\n(missing {n:?})");
        }
    }
    // a grid too large to expand is refused by its size before any case is built
    let mut huge = String::from("base = \"base.toml\"\n");
    for path in [
        "materials[0].friction",
        "materials[0].restitution",
        "materials[0].density",
        "materials[0].poisson_ratio",
        "materials[0].youngs_modulus",
        "particles[0].diameter",
    ] {
        huge.push_str(&format!(
            "[[parameters]]\npath = \"{path}\"\nvalues = [{}]\n",
            ["0.1"; 10].join(",")
        ));
    }
    let e = load(&dir, &huge).unwrap_err().to_string();
    assert!(
        e.contains("1000000 cases") && e.contains("at most 100000"),
        "{e}"
    );
}

#[test]
fn a_bad_value_in_one_case_is_refused_before_anything_is_written_or_run() {
    let dir = workdir("bad-case");
    let sweep = r#"
base = "base.toml"
[[parameters]]
name = "e"
path = "materials[0].restitution"
values = [0.5, 0.7, 0.9, 1.5]
[[parameters]]
name = "h0"
path = "particles[0].positions[0][2]"
values = [3e-3, 4.5e-3]
"#;
    let e = load(&dir, sweep).unwrap_err().to_string();
    // the first bad case is case 6 (e = 1.5, h0 = 3e-3): named with the field, value, range
    assert!(
        e.contains("case 006_e=1.5_h0=0.003")
            && e.contains("materials[0].restitution")
            && e.contains("1.5")
            && e.contains("(0.05, 1]"),
        "{e}"
    );
    // the command refuses it with exit status 1 and writes nothing
    let out = dir.join("runs");
    let run = Command::new(env!("CARGO_BIN_EXE_proppant"))
        .args(["sweep", "sweep.toml", "--out", "runs"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("case 006_e=1.5_h0=0.003"), "{stderr}");
    assert!(!out.exists(), "a refused sweep wrote {}", out.display());
    // a value only `proppant check` refuses (a particle outside the domain, a fixed step
    // above the DEM limit) is refused up front too
    let e = load(
        &dir,
        &sweep.replace("1.5", "0.8").replace("4.5e-3]", "9e-3]"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("case 001_e=0.5_h0=0.009") && e.contains("particles[0]"),
        "{e}"
    );
    let e = load(
        &dir,
        "base = \"base.toml\"\n[[parameters]]\nname = \"dt\"\npath = \"time.dem_dt\"\nvalues = [1e-7, 1e-3]\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("case 001_dt=0.001") && e.contains("dt") && e.contains("1e-3"),
        "{e}"
    );
}
