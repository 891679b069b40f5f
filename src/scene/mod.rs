//! Scene files: TOML in, a validated [`Scene`] out. A scene names only the
//! physics it needs; the builder allocates only that.

pub mod build;
pub mod check;
pub mod derived;
pub mod packing;
pub mod placement;
pub mod run;
pub mod schema;
pub mod validate;

pub use crate::simulation::{BuildReport, Simulation};
pub use build::build;
pub use check::{check, CheckReport};
pub use run::{run_scene, Progress, RunOptions, RunSummary};
pub use schema::Scene;

use crate::{Error, Result};
use std::path::Path;

impl Scene {
    /// Parse and validate TOML text; `file` names the source in every message.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Scene> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            Error::invalid(
                file,
                "the scene file",
                format!("valid scene TOML: {}", e.to_string().trim()),
            )
        })?;
        validate::validate(&scene, file)?;
        Ok(scene)
    }

    /// Read, parse and validate a scene file.
    pub fn load(path: &Path) -> Result<Scene> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            detail: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The fully resolved scene as TOML (defaults filled in), for `run.toml`.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| Error::Io {
            path: "run.toml".into(),
            detail: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DROP: &str = r#"
name = "rebound drop"
[domain]
size = [8e-3, 8e-3, 8e-3]
[[materials]]
name = "sand"
density = 2600.0
youngs_modulus = 5e6
poisson_ratio = 0.3
restitution = 0.5
friction = 0.6
[[particles]]
material = "sand"
diameter = 5e-4
placement = "explicit"
positions = [[4e-3, 4e-3, 4.5e-3]]
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "sand"
[time]
end = 0.05
"#;

    #[test]
    fn a_dem_only_scene_parses_with_defaults() {
        let s = Scene::from_toml_str(DROP, "drop.toml").unwrap();
        assert!(s.fluid.is_none());
        assert_eq!(s.gravity, [0.0, 0.0, -9.81]);
        assert_eq!(s.time.cfl, 0.5);
        assert_eq!(s.time.dem_dt, schema::TimeStep::default());
        let echoed = Scene::from_toml_str(&s.to_toml().unwrap(), "run.toml").unwrap();
        assert_eq!(echoed, s);
    }

    #[test]
    fn errors_name_file_field_value_and_range() {
        let bad = DROP.replace("diameter = 5e-4", "diameter = -5e-4");
        let e = Scene::from_toml_str(&bad, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("drop.toml")
                && e.contains("particles[0].diameter")
                && e.contains("-0.0005")
                && e.contains("> 0"),
            "{e}"
        );
        let typo = DROP.replace("friction = 0.6", "friktion = 0.6");
        let e = Scene::from_toml_str(&typo, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("drop.toml") && e.contains("friktion"), "{e}");
        let wrong_type = DROP.replace("density = 2600.0", "density = \"heavy\"");
        let e = Scene::from_toml_str(&wrong_type, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("density"), "{e}");
        let outside = DROP.replace(
            "positions = [[4e-3, 4e-3, 4.5e-3]]",
            "positions = [[4e-3, 4e-3, 9e-3]]",
        );
        let e = Scene::from_toml_str(&outside, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("positions[0]") && e.contains("inside the domain"),
            "{e}"
        );
        let e_bad = DROP.replace("restitution = 0.5", "restitution = 0.01");
        let e = Scene::from_toml_str(&e_bad, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("materials[0].restitution") && e.contains("(0.05, 1]"),
            "{e}"
        );
        let phi = DROP.replace(
            "placement = \"explicit\"\npositions = [[4e-3, 4e-3, 4.5e-3]]",
            "placement = \"random\"\nvolume_fraction = 0.8",
        );
        let e = Scene::from_toml_str(&phi, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("volume_fraction") && e.contains("0.74"), "{e}");
        let missing = DROP.replace("[time]\nend = 0.05\n", "");
        let e = Scene::from_toml_str(&missing, "drop.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("time"), "{e}");
    }

    #[test]
    fn fluid_grid_must_divide_domain() {
        let with_fluid = format!(
            "{DROP}\n[fluid]\ndensity = 1000.0\nviscosity = 0.003\ncell_size = 3e-3\n[fluid.boundary]\nx_min = {{ type = \"slip\" }}\nx_max = {{ type = \"slip\" }}\ny_min = {{ type = \"slip\" }}\ny_max = {{ type = \"slip\" }}\nz_min = {{ type = \"no-slip\" }}\nz_max = {{ type = \"outlet\" }}\n"
        );
        let e = Scene::from_toml_str(&with_fluid, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("fluid.cell_size") && e.contains("0.003"), "{e}");
        let ok = with_fluid.replace("cell_size = 3e-3", "cell_size = 1e-3");
        assert!(Scene::from_toml_str(&ok, "s.toml").is_ok());
    }
}

#[cfg(test)]
mod example_tests {
    use super::*;

    #[test]
    fn every_example_scene_is_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            // sweep files (`proppant sweep`, `*_sweep.toml`) are no scenes: tests/sweep*.rs
            let sweep = path.to_string_lossy().ends_with("_sweep.toml");
            if path.extension().is_some_and(|e| e == "toml") && !sweep {
                Scene::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                n += 1;
            }
        }
        assert!(n >= 4, "expected the four examples, found {n}");
    }
}
