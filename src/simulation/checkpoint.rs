//! Checkpoints of a whole [`Simulation`]: the scene, the DEM and fluid state and the
//! resolved coupling's previous rigid motions and interior fluid momenta, in the versioned, CRC-checked container of
//! [`crate::io::checkpoint`]. A restored run continues bit-identically.

use super::{BuildReport, Physics, Simulation};
use crate::coupling::resolved::FluidMomentum;
use crate::scene::build::{build_fluid, check_available, empty_dem, report_dem, report_fluid};
use crate::scene::schema::Scene;
use crate::{Error, Result};
use std::path::{Path, PathBuf};

impl Simulation {
    /// The complete dynamic state as checkpoint bytes (scene included).
    pub fn checkpoint(&self) -> Result<Vec<u8>> {
        let mut e = crate::io::checkpoint::begin();
        e.put(&self.scene.to_toml()?);
        e.put(&self.scene_dir.to_string_lossy().into_owned());
        e.put(&self.dem().is_some());
        if let Some(d) = self.dem() {
            d.encode_state(&mut e)?;
        }
        e.put(&self.fluid().is_some());
        if let Some(f) = self.fluid() {
            f.encode_state(&mut e);
        }
        let resolved = match &self.physics {
            Physics::Resolved(r) => Some(r),
            _ => None,
        };
        e.put(&resolved.is_some());
        if let Some(r) = resolved {
            let (v, w) = r.last_motions();
            e.put(&v.to_vec());
            e.put(&w.to_vec());
            // the fluid's momentum in each particle's volume at the end of the last step
            let interior: Vec<Option<([f64; 3], [f64; 3])>> = r
                .ib()
                .interior_momenta()
                .iter()
                .map(|m| m.map(|m| (m.linear, m.angular)))
                .collect();
            e.put(&interior);
        }
        Ok(crate::io::checkpoint::finish(e))
    }

    /// Rebuild from checkpoint bytes (`source` names the file in errors). The scene
    /// stored in the checkpoint is used, STL paths relative to the scene directory
    /// stored with it; [`Self::restore_with`] accepts a new end time and outputs.
    pub fn restore(bytes: &[u8], source: &str) -> Result<Simulation> {
        Self::restore_with(bytes, source, None)
    }

    /// As [`Self::restore`]; with `scene` (a scene and the file it was read from),
    /// that scene is used instead, and it must equal the stored one except for
    /// `[time] end` and `[output]`; its file's directory anchors STL paths.
    pub fn restore_with(
        bytes: &[u8],
        source: &str,
        scene: Option<(&Scene, &Path)>,
    ) -> Result<Simulation> {
        let mut d = crate::io::checkpoint::open(bytes, source)?;
        let text: String = d.get()?;
        let stored = Scene::from_toml_str(&text, &format!("{source} (stored scene)"))?;
        let stored_dir: String = d.get()?;
        let (scene, scene_dir) = match scene {
            None => (stored, PathBuf::from(stored_dir)),
            Some((s, file)) => {
                let mut comparable = s.clone();
                comparable.time.end = stored.time.end;
                comparable.output = stored.output.clone();
                if comparable != stored {
                    return Err(Error::invalid(
                        format!("{source}: the scene"),
                        "a scene that differs from the checkpoint's",
                        "the checkpointed scene, changed at most in [time] end and [output] (see run.toml of the first run)",
                    ));
                }
                (
                    s.clone(),
                    file.parent().unwrap_or(Path::new("")).to_path_buf(),
                )
            }
        };
        check_available(&scene, source)?;
        let mut report = BuildReport::default();
        let has_dem: bool = d.get()?;
        if has_dem == scene.particles.is_empty() {
            return Err(d.error("DEM state does not match the scene's particles"));
        }
        let dem = if has_dem {
            let mut sys = empty_dem(&scene, source, &scene_dir)?;
            sys.decode_state(&mut d)?;
            report_dem(&mut report, &sys);
            Some(sys)
        } else {
            None
        };
        let has_fluid: bool = d.get()?;
        if has_fluid != scene.fluid.is_some() {
            return Err(d.error("fluid state does not match the scene's [fluid]"));
        }
        let fluid = if has_fluid {
            let mut f = build_fluid(&scene, source)?
                .ok_or_else(|| d.error("the scene has no [fluid] to restore into"))?;
            f.decode_state(&mut d)?;
            report_fluid(&mut report, &f);
            Some(f)
        } else {
            None
        };
        let has_resolved: bool = d.get()?;
        let is_resolved = matches!(
            scene.coupling,
            crate::scene::schema::Coupling::Resolved { .. }
        );
        if has_resolved != is_resolved {
            return Err(d.error("resolved-coupling state does not match the scene's coupling"));
        }
        let last_motion = if has_resolved {
            let v: Vec<[f64; 3]> = d.get()?;
            let w: Vec<[f64; 3]> = d.get()?;
            if v.len() != w.len() {
                return Err(
                    d.error("resolved coupling: velocity and angular velocity counts differ")
                );
            }
            let interior: Vec<Option<([f64; 3], [f64; 3])>> = d.get()?;
            Some((v, w, interior))
        } else {
            None
        };
        if !d.is_at_end() {
            return Err(d.error("trailing bytes after the state"));
        }
        let mut sim = Simulation::assemble(scene, scene_dir, report, dem, fluid, true)?;
        if let (Physics::Resolved(r), Some((v, w, interior))) = (&mut sim.physics, last_motion) {
            r.prime(v, w);
            let interior: Vec<Option<FluidMomentum>> = interior
                .into_iter()
                .map(|m| m.map(|(linear, angular)| FluidMomentum { linear, angular }))
                .collect();
            r.ib_mut().set_interior_momenta(&interior);
        }
        Ok(sim)
    }
}
