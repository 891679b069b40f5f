//! Rough-fracture and STL walls in particle scenes: a particle dropped on a rough
//! fracture face comes to rest on it (the wall's contact force balances its weight),
//! a flat STL square gives the rebound of the equivalent plane, and a malformed or
//! misplaced STL file is refused by name.
//!
//! The grain has no rolling friction: with the constant-torque rolling model
//! (`rolling_friction = 0.1`) the resting grain's torque flips sign every step as
//! its angular velocity crosses zero, and its wall force then alternates in sign
//! from step to step (measured: tangential force +-2 % of the weight on this face,
//! +-0.7 % on a plane wall with the grain creeping at ~1e-6 m/s), a property of that
//! rolling model, not of the mesh contacts.

use proppant::scene::build::rough_fracture;
use proppant::scene::{build, Scene, Simulation};
use proppant::surface;
use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("proppant-walls-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const ROUGH: &str = include_str!("fixtures/rough_fracture_grain.toml");

/// Height (y) of the lower / upper face's element under (x, z), from the same
/// generator the builder uses.
fn faces_under(scene: &Scene, x: f64, z: f64) -> (f64, f64) {
    let (fracture, placement) = rough_fracture(scene, 0, "rough.toml").unwrap();
    let e = 1e-4;
    let lower = surface::quantise(&fracture.lower, e).unwrap();
    let upper = surface::quantise(&fracture.upper, e).unwrap();
    let i = ((x - placement.origin[0]) / e).floor() as usize;
    let j = ((z - placement.origin[1]) / e).floor() as usize;
    (
        placement.lower_datum + lower.at(i, j),
        placement.lower_datum + upper.at(i, j),
    )
}

#[test]
fn a_particle_dropped_on_a_rough_fracture_face_rests_on_it() {
    let scene = Scene::from_toml_str(ROUGH, "rough.toml").unwrap();
    let mut sim = build(&scene, Path::new("rough.toml")).unwrap();
    {
        let dem = sim.dem().unwrap();
        assert_eq!(dem.walls().len(), 2, "two fracture faces");
    }
    while sim.time() < scene.time.end {
        sim.step().unwrap();
    }
    let dem = sim.dem().unwrap();
    let p = dem.particles();
    let (x, r, m) = (p.position[0], p.radius[0], p.mass[0]);
    let weight = m * 9.81;
    // contact force = total force - gravity (no external force in a DEM-only scene)
    let contact: [f64; 3] = std::array::from_fn(|a| p.force[0][a] - m * scene.gravity[a]);
    let imbalance = (0..3)
        .map(|a| (contact[a] + m * scene.gravity[a]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        contact[1] > 0.5 * weight,
        "the wall carries the grain: contact force {contact:?}, weight {weight:e} N"
    );
    assert!(
        imbalance < 1e-3 * weight,
        "contact force {contact:?} vs weight {weight:e} N: imbalance {:.3e} of the weight",
        imbalance / weight
    );
    let speed = p.velocity[0].iter().map(|v| v * v).sum::<f64>().sqrt();
    eprintln!(
        "at rest on the rough face: imbalance {:.3e} of the weight, |v| = {speed:.3e} m/s",
        imbalance / weight
    );
    assert!(speed < 1e-4, "at rest: |v| = {speed:e} m/s");
    // on the lower face, not through it (and the fall was real: 0.4 mm to the mean plane)
    let (lower, upper) = faces_under(&scene, x[0], x[2]);
    assert!(
        x[1] - r > lower - 1e-2 * r && x[1] + r < upper,
        "centre y = {:e} m, radius {r:e} m, lower face {lower:e} m, upper face {upper:e} m",
        x[1]
    );
    assert!(x[1] < 1.0e-3 - 0.2e-3, "it fell: y = {:e}", x[1]);
}

#[test]
fn a_particle_crossing_the_periodic_seam_of_a_rough_face_stays_in_the_fracture() {
    // the grain slides along z across the periodic faces while resting on the wall
    let text = ROUGH
        .replace(
            "positions = [[1.0e-3, 1.0e-3, 1.0e-3]]",
            "positions = [[1.0e-3, 1.0e-3, 1.5e-3]]\nvelocity = [0.0, 0.0, 0.05]",
        )
        .replace("end = 0.2", "end = 0.1");
    let scene = Scene::from_toml_str(&text, "seam.toml").unwrap();
    let mut sim = build(&scene, Path::new("seam.toml")).unwrap();
    let mut crossed = false;
    while sim.time() < scene.time.end {
        let before = sim.dem().unwrap().particles().position[0][2];
        sim.step().unwrap();
        let p = &sim.dem().unwrap().particles();
        let (x, r) = (p.position[0], p.radius[0]);
        crossed |= (x[2] - before).abs() > 1e-3 || x[2] >= 2e-3;
        let z = x[2].rem_euclid(2e-3);
        let (lower, upper) = faces_under(&scene, x[0].rem_euclid(2e-3), z);
        assert!(
            x[1] - r > lower - 0.05 * r && x[1] + r < upper + 0.05 * r,
            "t = {:e}: centre {x:?}, lower face {lower:e}, upper face {upper:e}",
            sim.time()
        );
    }
    assert!(crossed, "the grain crossed the periodic seam");
}

const DROP: &str = include_str!("fixtures/drop_without_walls.toml");

const PLANE: &str = include_str!("fixtures/plane_wall_fragment.toml");

/// A flat square at z = 1 (file units mm), -1 .. 9 mm in x and y: two triangles.
const SQUARE_MM: &str = "solid floor
  facet normal 0 0 1
    outer loop
      vertex -1 -1 1
      vertex 9 -1 1
      vertex 9 9 1
    endloop
  endfacet
  facet normal 0 0 1
    outer loop
      vertex -1 -1 1
      vertex 9 9 1
      vertex -1 9 1
    endloop
  endfacet
endsolid floor
";

fn stl_wall(file: &str, extra: &str) -> String {
    // scale mm to m and move z = 1 mm down to z = 0
    format!(
        "\n[[walls]]\ntype = \"stl\"\npath = \"{file}\"\nmaterial = \"sand\"\nscale = 1e-3\ntranslation = [0.0, 0.0, -1e-3]\n{extra}"
    )
}

/// (z, vz) of the grain every 50 steps to the end.
fn trajectory(sim: &mut Simulation) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    while sim.time() < sim.scene().time.end {
        sim.run_steps(50).unwrap();
        let p = &sim.dem().unwrap().particles();
        out.push((p.position[0][2], p.velocity[0][2]));
    }
    out
}

#[test]
fn a_flat_stl_square_rebounds_like_the_plane() {
    let dir = temp_dir("stl-rebound");
    std::fs::write(dir.join("floor.stl"), SQUARE_MM).unwrap();
    let triangles = surface::stl::read(&mut SQUARE_MM.as_bytes()).unwrap();
    surface::stl::save(
        &dir.join("floor_binary.stl"),
        "floor",
        &triangles,
        surface::StlFormat::Binary,
    )
    .unwrap();
    let plane_scene = Scene::from_toml_str(&format!("{DROP}{PLANE}"), "plane.toml").unwrap();
    let reference = trajectory(&mut build(&plane_scene, &dir.join("plane.toml")).unwrap());
    let peak_after_bounce = |t: &[(f64, f64)]| {
        let first_up = t.iter().position(|s| s.1 > 0.0).unwrap();
        t[first_up..].iter().map(|s| s.0).fold(0.0, f64::max)
    };
    let h_ref = peak_after_bounce(&reference);
    // e = 0.9: the apex is about e^2 h0 above the floor (h0 = 4.5 mm - r)
    let e2 = (h_ref - 2.5e-4) / (4.5e-3 - 2.5e-4);
    assert!(e2 > 0.7 && e2 < 0.9, "plane rebound e^2 = {e2}");
    for file in ["floor.stl", "floor_binary.stl"] {
        let path = dir.join("stl.toml");
        let text = format!("{DROP}{}", stl_wall(file, ""));
        std::fs::write(&path, &text).unwrap();
        let scene = Scene::load(&path).unwrap();
        let mut sim = build(&scene, &path).unwrap();
        let dem = sim.dem().unwrap();
        assert!(matches!(
            dem.walls()[0].shape,
            proppant::dem::WallShape::Mesh(ref m) if m.triangle_count() == 2
        ));
        let t = trajectory(&mut sim);
        assert_eq!(t.len(), reference.len());
        for (k, (a, b)) in t.iter().zip(&reference).enumerate() {
            assert!(
                (a.0 - b.0).abs() <= 1e-12 && (a.1 - b.1).abs() <= 1e-9,
                "{file}, sample {k}: STL (z, vz) = {a:?}, plane {b:?}"
            );
        }
        let h = peak_after_bounce(&t);
        assert!(
            (h - h_ref).abs() <= 1e-9 * h_ref,
            "{file}: apex {h} vs {h_ref}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn malformed_or_misplaced_stl_files_are_refused_by_name() {
    let dir = temp_dir("stl-bad");
    let cases: [(&str, &[u8], &str); 5] = [
        ("garbage.stl", b"\xff\xfe not an stl at all", "neither a binary STL"),
        (
            "short_vertex.stl",
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\nendfacet\nendsolid x\n",
            "bad coordinate",
        ),
        ("empty.stl", b"solid x\nendsolid x\n", "no triangles"),
        (
            "degenerate.stl",
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 1\nvertex 2 0 1\nendloop\nendfacet\nendsolid x\n",
            "non-zero area",
        ),
        ("missing.stl", b"", "No such file"),
    ];
    for (name, bytes, why) in cases {
        if name != "missing.stl" {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        let path = dir.join("bad.toml");
        std::fs::write(&path, format!("{DROP}{}", stl_wall(name, ""))).unwrap();
        let scene = Scene::load(&path).unwrap();
        let e = build(&scene, &path).unwrap_err().to_string();
        assert!(
            e.contains("bad.toml")
                && e.contains("walls[0].path")
                && e.contains(name)
                && e.contains("readable STL")
                && e.contains(why),
            "{name}: {e}"
        );
    }
    // a wall that lies entirely outside the domain
    std::fs::write(dir.join("floor.stl"), SQUARE_MM).unwrap();
    let path = dir.join("outside.toml");
    let text = format!("{DROP}{}", stl_wall("floor.stl", "")).replace(
        "translation = [0.0, 0.0, -1e-3]",
        "translation = [0.0, 0.0, -2e-2]",
    );
    std::fs::write(&path, text).unwrap();
    let scene = Scene::load(&path).unwrap();
    let e = build(&scene, &path).unwrap_err().to_string();
    assert!(
        e.contains("outside.toml")
            && e.contains("walls[0]")
            && e.contains("reaching into the domain"),
        "{e}"
    );
    // a zero scale is refused by the validator
    let text =
        format!("{DROP}{}", stl_wall("floor.stl", "")).replace("scale = 1e-3", "scale = 0.0");
    let e = Scene::from_toml_str(&text, "zero.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("walls[0].scale") && e.contains("> 0"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}
