//! Checkpointing of a [`FluidSolver`]: the face velocities, pressure, void
//! fractions, momentum source, time and step count, the mean-velocity forcing
//! state and the Adams-Bashforth history, so a restored solver continues
//! bit-identically. Geometry, boundaries, masks and solver back-ends are rebuilt
//! from the scene.
//!
//! Use: `fluid.encode_state(&mut encoder)` when writing a checkpoint,
//! `fluid.decode_state(&mut decoder)?` on a solver built from the same scene. The
//! destructuring lists every field without `..`: a new field is a compile error here
//! until the checkpoint handles it.

use super::state::FluidSolver;
use crate::fluid::StaggeredField;
use crate::io::checkpoint::{Decoder, Encoder};
use crate::Result;

fn put_fields(e: &mut Encoder, fields: &[StaggeredField]) {
    for f in fields {
        e.put(&f.data);
    }
}

fn get_fields(d: &mut Decoder, fields: &mut [StaggeredField], what: &str) -> Result<()> {
    for f in fields {
        let data: Vec<f64> = d.get()?;
        if data.len() != f.data.len() {
            return Err(d.error(&format!(
                "{what}: {} values for a grid field of {}",
                data.len(),
                f.data.len()
            )));
        }
        f.data = data;
    }
    Ok(())
}

fn get_cells(d: &mut Decoder, into: &mut Vec<f64>, what: &str) -> Result<()> {
    let data: Vec<f64> = d.get()?;
    if data.len() != into.len() {
        return Err(d.error(&format!(
            "{what}: {} values for {} cells",
            data.len(),
            into.len()
        )));
    }
    *into = data;
    Ok(())
}

impl FluidSolver {
    /// Append the dynamic state to a checkpoint.
    pub fn encode_state(&self, e: &mut Encoder) {
        let FluidSolver {
            grid: _,      // from the scene
            density: _,   // from the scene
            viscosity: _, // from the scene
            gravity: _,   // from the scene
            velocity,
            p,
            void_fraction,
            void_fraction_previous,
            momentum_source,
            drag_coefficient,
            volume_averaging: _, // from the scene's coupling
            numerics: _,         // from the scene
            time,
            steps,
            boundaries: _, // from the scene
            solid: _,      // from the scene (rough walls regenerated from their seed)
            masks: _,      // derived from boundaries and solid
            active: _,     // derived from the grid and boundaries
            forcing: _,    // from the scene
            forcing_acceleration,
            forcing_lead,
            alpha_face,
            alpha_face_previous: _, // rebuilt from void_fraction_previous every step
            transport: _,           // rebuilt from alpha_face and velocity every step
            adv,
            adv_prev,
            history,
            star: _,    // predictor scratch, rewritten every step
            cg: _,      // solver scratch
            poisson: _, // coefficients rebuilt at every projection
            backend: _, // FFT plans / multigrid hierarchy, derived
            phi: _,     // zeroed before every pressure solve
            rhs: _,     // scratch
            scratch: _, // scratch
        } = self;
        put_fields(e, velocity);
        e.put(p);
        e.put(void_fraction);
        e.put(void_fraction_previous);
        for s in momentum_source {
            e.put(s);
        }
        e.put(drag_coefficient);
        e.put(time);
        e.put(steps);
        e.put(forcing_acceleration);
        e.put(forcing_lead);
        for a in alpha_face {
            e.put(a);
        }
        put_fields(e, adv);
        put_fields(e, adv_prev);
        e.put(&history.map(|(dt, viscous)| (dt, viscous)));
    }

    /// Overwrite the dynamic state of a solver freshly built from the same scene.
    pub fn decode_state(&mut self, d: &mut Decoder) -> Result<()> {
        get_fields(d, &mut self.velocity, "fluid velocity")?;
        get_cells(d, &mut self.p, "fluid pressure")?;
        get_cells(d, &mut self.void_fraction, "void fraction")?;
        get_cells(
            d,
            &mut self.void_fraction_previous,
            "previous void fraction",
        )?;
        for s in &mut self.momentum_source {
            get_cells(d, s, "momentum source")?;
        }
        get_cells(
            d,
            &mut self.drag_coefficient,
            "implicit momentum-exchange coefficient",
        )?;
        self.time = d.get()?;
        self.steps = d.get()?;
        self.forcing_acceleration = d.get()?;
        self.forcing_lead = d.get()?;
        for a in &mut self.alpha_face {
            get_cells(d, a, "face void fraction")?;
        }
        get_fields(d, &mut self.adv, "advection history")?;
        get_fields(d, &mut self.adv_prev, "advection history")?;
        self.history = d.get::<Option<(f64, bool)>>()?;
        Ok(())
    }
}
