//! The boundary stage of the step: ghost values from the boundary conditions before
//! the predictor, the mean-velocity forcing (a uniform correction of the predictor's
//! bulk velocity, OpenFOAM's meanVelocityForce, accumulated into the forcing
//! acceleration G) and the hand-over of the predictor's u* to the projection with its
//! ghosts refreshed.

use crate::fluid::momentum::fill_ghosts;
use crate::fluid::FluidSolver;

impl FluidSolver {
    /// Refresh the ghost values of every velocity component from the boundaries.
    pub(super) fn refresh_ghosts(&mut self) {
        for d in 0..3 {
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
    }

    /// Mean-velocity forcing: make the predictor's bulk velocity along the forcing
    /// axis exactly `target + lead` before projecting; G += correction / dt.
    pub(super) fn apply_mean_velocity_forcing(&mut self, dt: f64) {
        if let Some(fc) = self.forcing {
            let a = fc.axis;
            let faces = &self.masks.free_faces[a];
            if !faces.is_empty() {
                let sum: f64 = faces.iter().map(|ff| self.star[a].data[ff.c]).sum();
                // (target + lead): what a later coupling stage removes is put back here.
                let correction = fc.target + self.forcing_lead - sum / faces.len() as f64;
                let star = &mut self.star[a];
                for ff in faces {
                    star.data[ff.c] += correction;
                }
                self.forcing_acceleration += correction / dt;
            }
        }
    }

    /// Make the predictor's u* the velocity (ghosts refreshed) for the projection.
    pub(super) fn take_predicted_velocity(&mut self) {
        for d in 0..3 {
            std::mem::swap(&mut self.velocity[d], &mut self.star[d]);
            fill_ghosts(&mut self.velocity[d], &self.grid, &self.boundaries, false);
        }
    }
}
