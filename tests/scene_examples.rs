//! The example scenes run end to end with `run_scene` (as `proppant run` does) and
//! their VTK output parses back with the element counts it declares; examples naming
//! physics not in this build are refused by name, never with a panic.

use proppant::io::vtk::read_vtk;
use proppant::scene::{run_scene, RunOptions, Scene};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("proppant-ex-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Run an example into a fresh directory, with its end time cut to `end` when
/// given (the scene copied next to the output); check run.toml, series.csv and
/// every VTK file.
fn run_and_read_back(name: &str, end: Option<f64>) -> (PathBuf, usize) {
    let out = temp_dir(name);
    let mut quiet = |_: &proppant::scene::Progress| {};
    let mut scene = Scene::load(&example(name)).unwrap();
    let path = match end {
        None => example(name),
        Some(end) => {
            scene.time.end = end;
            std::fs::create_dir_all(&out).unwrap();
            let p = out.join(name);
            std::fs::write(&p, scene.to_toml().unwrap()).unwrap();
            p
        }
    };
    let summary = run_scene(
        &path,
        &RunOptions {
            out: out.clone(),
            restart: None,
        },
        &mut quiet,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(summary.time >= scene.time.end * (1.0 - 1e-6));
    // run.toml is the resolved scene and reads back to the same scene
    let echoed = Scene::load(&out.join("run.toml")).unwrap();
    assert_eq!(echoed, scene);
    // one CSV row per output
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let files_per_output = scene.particles.len().min(1) + scene.fluid.iter().count();
    assert_eq!(
        (series.lines().count() - 1) * files_per_output,
        summary.vtk_files.len()
    );
    assert!(!summary.vtk_files.is_empty());
    for f in &summary.vtk_files {
        let v = read_vtk(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        if f.extension().is_some_and(|e| e == "vtp") {
            assert_eq!(v.file_type, "PolyData");
            let n = v.number_of_points.unwrap();
            for array in ["velocity", "force", "radius", "Points"] {
                assert!(v.array(array).is_some(), "{}: no {array}", f.display());
            }
            assert!(v.array("radius").unwrap().2.iter().all(|r| *r > 0.0));
            assert_eq!(v.array("Points").unwrap().2.len(), 3 * n);
        } else {
            assert_eq!(v.file_type, "ImageData");
            let e = v.whole_extent.unwrap();
            let cells = (e[1] - e[0]) * (e[3] - e[2]) * (e[5] - e[4]);
            for array in ["velocity", "pressure", "void_fraction", "solid"] {
                assert!(v.array(array).is_some(), "{}: no {array}", f.display());
            }
            assert_eq!(v.array("pressure").unwrap().2.len(), cells);
        }
    }
    let mut listed = 0;
    for pvd in ["particles.pvd", "fluid.pvd"] {
        if let Ok(text) = std::fs::read_to_string(out.join(pvd)) {
            listed += text.matches("<DataSet").count();
        }
    }
    assert_eq!(listed, summary.vtk_files.len());
    (out, summary.vtk_files.len())
}

#[test]
fn rebound_drop_runs_and_its_vtk_parses_back() {
    let (out, files) = run_and_read_back("rebound_drop.toml", None);
    assert!(files >= 2);
    // the grain fell, bounced (upward velocity) and stayed above the floor
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let vz: Vec<f64> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(8).unwrap().parse().unwrap())
        .collect();
    assert!(vz.iter().any(|v| *v > 0.05), "no rebound: {vz:?}");
    for f in std::fs::read_dir(&out).unwrap() {
        let p = f.unwrap().path();
        if p.extension().is_some_and(|e| e == "vtp") {
            let z = read_vtk(&p).unwrap().array("Points").unwrap().2[2];
            assert!(z > 2.4e-4 && z < 4.6e-3, "{}: z = {z}", p.display());
        }
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn rough_fracture_channel_runs_and_its_vtk_parses_back() {
    // 6 ms instead of 0.2 s keeps the test short; the full example runs with proppant run
    let (out, files) = run_and_read_back("rough_fracture_channel.toml", Some(6e-3));
    assert!(files >= 2);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let last: Vec<f64> = series
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // the forcing holds the bulk velocity at the scene's 0.05 m/s and needs a pressure drop
    assert!((last[5] - 0.05).abs() < 1e-3, "bulk velocity {}", last[5]);
    assert!(last[6] > 0.0 && last[4] > 0.0, "{last:?}");
    // the rough walls are solid cells in the grid file
    let vti = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "vti"))
        .unwrap();
    let solid = read_vtk(&vti).unwrap().array("solid").unwrap().2.clone();
    let fraction = solid.iter().sum::<f64>() / solid.len() as f64;
    // aperture 1 mm of a 2 mm box: about half the cells are rock
    assert!(
        fraction > 0.35 && fraction < 0.65,
        "solid fraction {fraction}"
    );
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn settling_unresolved_runs_and_its_vtk_parses_back() {
    // 10 ms of the example's 0.1 s
    let (out, files) = run_and_read_back("settling_unresolved.toml", Some(0.01));
    assert!(files >= 2);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let column = |name: &str| {
        let header = series.lines().next().unwrap();
        header.split(',').position(|c| c == name).unwrap()
    };
    let last: Vec<f64> = series
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // falling (drag-limited, not free fall: g t = 0.098 m/s after 10 ms) and the fluid moved
    let vz = last[column("mean_velocity_z_m_s")];
    assert!(vz < -0.01 && vz > -0.06, "vz = {vz}");
    let energy = last[column("fluid_kinetic_energy_J")];
    assert!(energy > 0.0, "fluid kinetic energy {energy}");
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn slot_conveyance_resolved_runs_and_its_vtk_parses_back() {
    // 1 ms of the example's 5 ms
    let (out, files) = run_and_read_back("slot_conveyance_resolved.toml", Some(1e-3));
    assert!(files >= 2);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let last: Vec<f64> = series
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // the flow carries the particle downstream, slower than the 1.5 x 0.05 m/s centreline
    let vx = last[6];
    assert!(vx > 0.0 && vx < 0.075, "vx = {vx}");
    // a resolved checkpoint restarts (bit-identity: tests/scene_restart.rs)
    let r = run_scene(
        &out.join("slot_conveyance_resolved.toml"),
        &RunOptions {
            out: out.clone(),
            restart: Some(out.join("checkpoint.bin")),
        },
        &mut |_| {},
    )
    .unwrap();
    assert!(r.time >= 1e-3 * (1.0 - 1e-6));
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn rough_fracture_settling_runs_and_its_grains_stay_in_the_fracture() {
    // 30 ms of the example's 0.1 s: the grains have fallen to the bottom plane
    let (out, files) = run_and_read_back("rough_fracture_settling.toml", Some(0.03));
    assert!(files >= 2);
    let scene = Scene::load(&example("rough_fracture_settling.toml")).unwrap();
    let (fracture, placement) =
        proppant::scene::build::rough_fracture(&scene, 0, "rough_fracture_settling.toml").unwrap();
    let e = 1e-4;
    let lower = proppant::surface::quantise(&fracture.lower, e).unwrap();
    let upper = proppant::surface::quantise(&fracture.upper, e).unwrap();
    let last = std::fs::read_dir(&out)
        .unwrap()
        .map(|f| f.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "vtp"))
        .max()
        .unwrap();
    let v = read_vtk(&last).unwrap();
    let points = &v.array("Points").unwrap().2;
    let radius = &v.array("radius").unwrap().2;
    assert_eq!(radius.len(), 40, "no grain lost");
    let mut touching = 0;
    let mut mean_z = 0.0;
    for (x, r) in points.chunks(3).zip(radius) {
        let i = ((x[0].rem_euclid(4e-3) - placement.origin[0]) / e).floor() as usize;
        let j = ((x[2] - placement.origin[1]) / e).floor() as usize;
        let lo = placement.lower_datum + lower.at(i, j);
        let hi = placement.lower_datum + upper.at(i, j);
        // between the two faces (not through either) and above the bottom plane
        assert!(
            x[1] - r > lo - 0.05 * r && x[1] + r < hi + 0.05 * r && x[2] > 0.9 * r,
            "grain at {x:?} (r = {r}) outside the fracture: faces {lo:e} .. {hi:e}"
        );
        // within a quarter radius of the face element under the centre (a grain resting
        // against a higher neighbouring element sits a little further from this one)
        if x[1] - r < lo + 0.25 * r || x[1] + r > hi - 0.25 * r {
            touching += 1;
        }
        mean_z += x[2] / 40.0;
    }
    assert!(touching >= 4, "only {touching} grains against a rough face");
    // the grains fell from 1-3.9 mm into a bed of a few layers at the bottom
    assert!(mean_z < 1.2e-3, "mean height {mean_z:e} m");
    let _ = std::fs::remove_dir_all(out);
}
