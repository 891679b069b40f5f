//! Rough fracture faces (seed sections 2.1.4, 3.2, 4.4, 6.2.1, 7.2.1).
//!
//! - [`profile`]: 1-D fractional Brownian motion profiles by Fourier filtering (Saupe 1988).
//! - [`psd`]: the 1-D power spectral density by Welch's method and the fractal
//!   dimension from its log-log slope (seed section 4.4), fitted with
//!   [`crate::analysis::linear_fit`] as the roughness-length slope is.
//! - [`roughness_length`]: the roughness-length estimator (Malinverno 1990, seed eq 4.3).
//! - [`spectral2d`]: 2-D self-affine surfaces by spectral synthesis (Brown 1995),
//!   with anisotropy, roll-off/cutoff and Brown's mismatched wall pairs.
//! - [`heightfield`]: a wall z(x, y): exact RMS scaling, sub-windows, rows/columns.
//! - [`fracture`]: two walls (matched or mismatched) and the aperture field.
//! - [`discretise`]: square surface elements and the fluid solver's solid-cell mask.
//! - [`mesh`]: triangulated walls for the DEM (staircase or smooth), Laplacian smoothing.
//! - [`stl`]: binary and ASCII STL export / import.
//!
//! Typical use (seed sections 3.2, 6.2.1): generate, cut, rescale, build walls,
//! discretise for both solvers:
//!
//! ```
//! use proppant::surface::*;
//! let square = brown_surface(&SurfaceSpec::isotropic(256, 5e-5, 2.25, 2.5e-4, 1))?;
//! let mut wall = square.window(0.0, 0.0, 10e-3, 4.5e-3)?; // 10 mm x 4.5 mm
//! wall.scale_to_rms(2.5e-4)?;                              // RMS 0.25 mm
//! let fracture = Fracture::matched(wall, 1e-3)?;            // a = 1 mm
//! let grid = proppant::fluid::Grid::new(200, 60, 90, 5e-5, [0.0, -1e-3, 0.0])?;
//! let placement = WallPlacement { normal_axis: 1, lower_datum: 0.0, origin: [0.0, 0.0] };
//! let solid: Vec<bool> = solid_cell_mask(&fracture, 1e-4, &grid, &placement)?;
//! let (lower, upper) = fracture_wall_meshes(&fracture, 1e-4, &placement, 0.5, 1)?;
//! let dem_triangles: Vec<[[f64; 3]; 3]> = lower.triangle_soup();
//! # assert_eq!(solid.len(), grid.cells());
//! # assert!(!dem_triangles.is_empty() && !upper.triangles.is_empty());
//! # Ok::<(), proppant::Error>(())
//! ```
//!
//! Exponent conventions (reference-data README, "Fractal exponents"): a 1-D
//! profile PSD ~ k^-beta with beta = 2H + 1 gives D_profile = 2 - H = (5 - beta)/2;
//! an isotropic 2-D PSD ~ q^-(2+2H) gives D_surface = 3 - H = D_profile + 1.

pub mod discretise;
pub mod fracture;
pub mod heightfield;
pub mod mesh;
pub mod profile;
pub mod psd;
pub mod roughness_length;
pub mod spectral2d;
pub mod stl;

pub use discretise::{in_plane_axes, quantise, solid_cell_mask, WallPlacement};
pub use fracture::{ApertureStats, Fracture};
pub use heightfield::HeightField;
pub use mesh::{fracture_wall_meshes, triangle_normal, Facing, TriangleMesh};
pub use profile::ProfileGenerator;
pub use profile::{fbm_profile, profile_spectral_exponent, ProfileSpec};
pub use psd::{psd_dimension, welch_psd, Psd, PsdOptions};
pub use psd::{Detrend, PsdEstimator, Window};
pub use roughness_length::{
    roughness_length_curve, roughness_length_dimension, RoughnessLengthOptions,
};
pub use spectral2d::{brown_mismatched_pair, brown_surface, surface_hurst, SurfaceSpec};
pub use stl::{StlFormat, Triangle};

/// What a fractal-dimension estimator returns: the dimension and the fit behind it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DimensionEstimate {
    /// Profile fractal dimension D_profile (1 < D < 2 for a self-affine profile).
    pub dimension: f64,
    /// The fitted log-log slope the dimension was computed from.
    pub slope: f64,
    /// Coefficient of determination of the log-log fit.
    pub r_squared: f64,
    /// Number of points in the fit.
    pub fit_points: usize,
}
