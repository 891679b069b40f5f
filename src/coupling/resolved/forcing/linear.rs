//! The linear interpolated forcing (Fadlun et al. 2000): inside faces rigid, the covered
//! faces of the first outside layer set from a line through the surface and the next face
//! out ([`WallProfile::Linear`]).

use super::interpolated::{impose_interpolated, WallProfile};
use super::{IbForcing, MomentumExchange, RigidMotion};
use crate::coupling::resolved::coverage::{MacLayouts, ParticleCoverage};

/// The linear interpolated forcing (scene name `linear`) on the covered faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Linear;

impl IbForcing for Linear {
    const NAME: &'static str = "linear";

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
            WallProfile::Linear,
            scratch,
        )
    }
}
