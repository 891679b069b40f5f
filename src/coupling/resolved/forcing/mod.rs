//! Immersed-boundary forcings: imposing the rigid-body velocity on the covered MAC faces
//! (seed section 3.1.4, step 2 of the three-step process; Hager 2014, Shirgaonkar et al.
//! 2009) and recording the momentum that the imposition gave the fluid (the direct-forcing
//! momentum exchange of Uhlmann 2005, eq 18-19: f = (u_target - u*) / dt).
//!
//! One file per forcing, each a unit struct implementing [`IbForcing`]:
//! [`volume_fraction`] (the seed's blend), [`linear`] and [`quadratic`] (interpolated
//! forcings, sharing [`interpolated`]). The one list of all forcings is the
//! `ib_forcings!` invocation below; it makes [`ForcingScheme`], which a scene names in
//! `coupling.forcing` and whose one `match` the coupling's particle loop dispatches
//! through (static). To add a forcing: copy `linear.rs`, implement [`IbForcing`], declare
//! the module below and add one line `Variant => file::Struct,` to the list.

pub mod interpolated;
pub mod linear;
pub mod quadratic;
pub mod volume_fraction;

pub use interpolated::{first_layer_slip, impose_interpolated, WallProfile};
pub use linear::Linear;
pub use quadratic::Quadratic;
pub use volume_fraction::{impose_rigid_velocity, VolumeFraction};

use super::coverage::{MacLayouts, ParticleCoverage};
use crate::coupling::named::{serde_by_name, ByName};

/// Translational and angular velocity of a rigid particle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RigidMotion {
    /// Centre velocity u_p [m/s].
    pub velocity: [f64; 3],
    /// Angular velocity omega [rad/s].
    pub angular_velocity: [f64; 3],
}

impl RigidMotion {
    /// Rigid-body velocity u_p + omega x r at offset `r` from the centre [m/s].
    #[inline]
    pub fn velocity_at(&self, r: [f64; 3]) -> [f64; 3] {
        let w = self.angular_velocity;
        [
            self.velocity[0] + w[1] * r[2] - w[2] * r[1],
            self.velocity[1] + w[2] * r[0] - w[0] * r[2],
            self.velocity[2] + w[0] * r[1] - w[1] * r[0],
        ]
    }
}

/// Momentum (and its moment about the particle centre) that one imposition added
/// to the fluid: J = rho_f sum alpha (u_target - u*) h^3 [kg m/s], L = sum r x dJ [kg m^2/s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MomentumExchange {
    pub impulse: [f64; 3],
    pub angular_impulse: [f64; 3],
}

/// An immersed-boundary forcing: how the rigid-body velocity is imposed on a particle's
/// covered faces.
pub trait IbForcing {
    /// Name in scenes (`coupling.forcing`).
    const NAME: &'static str;

    /// Shell beyond the covered faces that the coverage must list for this forcing [m]
    /// (`h`: the cell size).
    fn shell(_h: f64) -> f64 {
        0.0
    }

    /// Impose `motion` on the faces of `coverage` in the face velocities `velocity[axis]`
    /// and return the momentum given to the fluid. `h` is the cell size [m], `radius` the
    /// particle's [m]; `scratch` is a reusable buffer.
    #[allow(clippy::too_many_arguments)]
    fn impose(
        coverage: &ParticleCoverage,
        layouts: &MacLayouts,
        motion: &RigidMotion,
        velocity: [&mut [f64]; 3],
        fluid_density: f64,
        h: f64,
        radius: f64,
        scratch: &mut Vec<f64>,
    ) -> MomentumExchange;
}

/// Makes [`ForcingScheme`] from the list of forcings: one variant per forcing, the list,
/// the names and the static dispatch of every [`IbForcing`] item.
macro_rules! ib_forcings {
    ($($(#[$attr:meta])* $variant:ident => $forcing:ty,)+) => {
        /// How the rigid-body velocity is imposed on the covered faces (one variant per
        /// forcing of the list in `coupling/resolved/forcing/mod.rs`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub enum ForcingScheme {
            $($(#[$attr])* $variant,)+
        }

        impl ForcingScheme {
            /// Every forcing, in list order.
            pub const ALL: &'static [ForcingScheme] = &[$(ForcingScheme::$variant,)+];

            /// Shell beyond the covered faces that the coverage must list [m].
            pub fn shell(self, h: f64) -> f64 {
                match self {
                    $(ForcingScheme::$variant => <$forcing as IbForcing>::shell(h),)+
                }
            }

            /// Impose the rigid motion, see [`IbForcing::impose`].
            #[allow(clippy::too_many_arguments)]
            #[inline]
            pub fn impose(
                self,
                coverage: &ParticleCoverage,
                layouts: &MacLayouts,
                motion: &RigidMotion,
                velocity: [&mut [f64]; 3],
                fluid_density: f64,
                h: f64,
                radius: f64,
                scratch: &mut Vec<f64>,
            ) -> MomentumExchange {
                match self {
                    $(ForcingScheme::$variant => <$forcing as IbForcing>::impose(
                        coverage, layouts, motion, velocity, fluid_density, h, radius, scratch,
                    ),)+
                }
            }
        }

        impl ByName for ForcingScheme {
            const NAMES: &'static [&'static str] = &[$(<$forcing as IbForcing>::NAME,)+];

            fn name(&self) -> &'static str {
                match self {
                    $(ForcingScheme::$variant => <$forcing as IbForcing>::NAME,)+
                }
            }

            fn from_name(name: &str) -> Option<Self> {
                ForcingScheme::ALL.iter().copied().find(|f| f.name() == name)
            }
        }
    };
}

ib_forcings! {
    /// The seed's weighting: u <- (1 - alpha) u + alpha u_rb once per step (Hager 2014).
    /// Its steady state depends on dt through the cut faces (they relax by alpha per step).
    VolumeFraction => volume_fraction::VolumeFraction,
    /// Inside faces rigid, the covered faces of the first outside layer linearly
    /// interpolated (Fadlun et al. 2000). An option (the default until 2026-12-15).
    /// Measured (Stokes array, with the mean-velocity lead) 1-13 % too much drag at 8-12
    /// cells per diameter, varying by up to 10 % with the sphere's sub-cell position;
    /// isolated sphere at 8 cells per diameter: Re = 10 +2.08 %, Re = 54 +3.71 %.
    Interpolated => linear::Linear,
    /// Inside faces rigid, EVERY first-layer face (outside, with an inside neighbour along
    /// an axis, up to one cell out: Fadlun et al. 2000's forcing points) reconstructed from
    /// a quadratic profile along the grid line ([`WallProfile::Quadratic`]). The default: in
    /// Stokes flow far better than the linear forcing (array K within 2.3 % over sub-cell
    /// positions, resolutions of 8-12 cells per diameter and steps; wall settling within
    /// 2.5 %), as good for a settling sphere and the wake ratio, but worse for a fixed
    /// isolated sphere at finite Re on 8 cells per diameter (Re = 10 +3.64 %, Re = 54
    /// +6.05 %; equal to the linear forcing from 12 cells per diameter); the measurements
    /// are in the resolved benchmarks' notes.
    #[default]
    QuadraticInterpolated => quadratic::Quadratic,
}

serde_by_name!(ForcingScheme);

/// Add r x (dm e_axis) to `moment`.
#[inline]
pub(crate) fn add_moment(moment: &mut [f64; 3], r: [f64; 3], axis: usize, dm: f64) {
    match axis {
        0 => {
            moment[1] += r[2] * dm;
            moment[2] -= r[1] * dm;
        }
        1 => {
            moment[2] += r[0] * dm;
            moment[0] -= r[2] * dm;
        }
        _ => {
            moment[0] += r[1] * dm;
            moment[1] -= r[0] * dm;
        }
    }
}

/// The tests' set-up shared by the forcings: a 0.5 mm sphere off the nodes of a 20^3 grid of
/// 0.1 mm cells and its coverage: (grid, layouts, coverage, centre, radius).
#[cfg(test)]
fn test_sphere_coverage() -> (
    crate::fluid::Grid,
    MacLayouts,
    ParticleCoverage,
    [f64; 3],
    f64,
) {
    let grid = crate::fluid::Grid::new(20, 20, 20, 1e-4, [0.0; 3]).unwrap();
    let layouts = MacLayouts::new(&grid, [false; 3]);
    let centre = [1.0e-3 + 1.3e-5, 0.98e-3, 1.01e-3];
    let radius = 5.0e-4;
    let mut cov = ParticleCoverage::default();
    cov.compute(&layouts, centre, radius);
    (grid, layouts, cov, centre, radius)
}
