//! Sphere geometry shared by the couplings and the correlations.

use std::f64::consts::PI;

/// Volume of a sphere of radius `r`, V = (4/3) pi r^3 [m^3].
#[inline]
pub fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r
}

/// Volume of a sphere of diameter `d`, V = (pi/6) d^3 [m^3] (the form the suspension drag
/// laws use; it rounds differently from [`sphere_volume`] of d/2).
#[inline]
pub fn sphere_volume_from_diameter(d: f64) -> f64 {
    PI * d * d * d / 6.0
}
