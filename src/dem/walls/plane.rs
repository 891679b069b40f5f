//! An infinite plane wall, two-sided like the LIGGGHTS user documentation's `xplane` /
//! `yplane` / `zplane` primitives: the contact normal points from the plane to the sphere.

use super::{ContactSet, SurfaceContact, WallGeometry};
use crate::dem::vec3::{dot, norm, scale, sub};
use crate::{Error, Result};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneWall {
    /// A point of the plane [m].
    pub point: [f64; 3],
    /// Unit normal.
    pub normal: [f64; 3],
}

impl PlaneWall {
    /// A plane through `point` with normal `normal` (normalised here; must be non-zero).
    pub fn new(point: [f64; 3], normal: [f64; 3]) -> Result<Self> {
        let len = norm(normal);
        if !(len.is_finite() && len > 0.0) || point.iter().any(|p| !p.is_finite()) {
            return Err(Error::invalid(
                "plane wall normal",
                format!("{normal:?} at {point:?}"),
                "a finite non-zero normal and a finite point",
            ));
        }
        Ok(Self {
            point,
            normal: scale(normal, 1.0 / len),
        })
    }

    /// Unsigned distance of x from the plane.
    #[inline]
    pub fn distance(&self, x: [f64; 3]) -> f64 {
        dot(sub(x, self.point), self.normal).abs()
    }

    #[inline]
    pub fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        let s = dot(sub(x, self.point), self.normal);
        let distance = s.abs();
        if distance < reach && distance > 0.0 {
            let normal = if s > 0.0 {
                self.normal
            } else {
                scale(self.normal, -1.0)
            };
            out.push(SurfaceContact {
                point: sub(x, scale(normal, distance)),
                normal,
                distance,
            });
        }
    }
}

impl WallGeometry for PlaneWall {
    #[inline]
    fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        PlaneWall::contacts(self, x, reach, out)
    }
    /// The plane's own distance (it has no bounding box).
    #[inline]
    fn bounding_box_distance(&self, x: [f64; 3]) -> f64 {
        self.distance(x)
    }
}
