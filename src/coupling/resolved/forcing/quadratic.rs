//! The quadratic interpolated forcing: inside faces rigid, every first-layer face (the
//! coverage lists a one-cell shell beyond the covered faces) set from the quadratic profile
//! through the surface and the next two faces along the grid line
//! ([`WallProfile::Quadratic`]).

use super::interpolated::{impose_interpolated, WallProfile};
use super::{IbForcing, MomentumExchange, RigidMotion};
use crate::coupling::resolved::coverage::{MacLayouts, ParticleCoverage};

/// The quadratic interpolated forcing (scene name `quadratic`, the default).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quadratic;

impl IbForcing for Quadratic {
    const NAME: &'static str = "quadratic";

    /// One cell: every first-layer face is a forcing point.
    fn shell(h: f64) -> f64 {
        h
    }

    #[inline]
    fn impose(
        coverage: &ParticleCoverage,
        layouts: &MacLayouts,
        motion: &RigidMotion,
        velocity: [&mut [f64]; 3],
        fluid_density: f64,
        _h: f64,
        radius: f64,
        scratch: &mut Vec<f64>,
    ) -> MomentumExchange {
        impose_interpolated(
            coverage,
            layouts,
            motion,
            velocity,
            fluid_density,
            radius,
            WallProfile::Quadratic,
            scratch,
        )
    }
}
