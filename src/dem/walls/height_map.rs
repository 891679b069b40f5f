//! A wall that is a height map z(x, y) on a regular grid ([`WallHeightMap`]; distinct
//! from the generated rough surface `crate::surface::HeightField` it is often built
//! from): two triangles per grid cell, found by cell lookup, contacts by the face / edge /
//! vertex rules of [`super::triangle`].

use super::triangle::{box_distance, Resolver};
use super::{ContactSet, WallGeometry};
use crate::{Error, Result};

/// A height field z(x, y) on a regular grid of `nx x ny` points with spacing (dx, dy)
/// from `origin` (x0, y0); each grid cell is split into two triangles along its
/// (i, j)-(i+1, j+1) diagonal. Contacts follow the same rules as [`super::WallMesh`].
#[derive(Debug, Clone)]
pub struct WallHeightMap {
    pub nx: usize,
    pub ny: usize,
    pub spacing: [f64; 2],
    pub origin: [f64; 2],
    /// Heights, `heights[i + nx * j]` at (x0 + i dx, y0 + j dy) [m].
    pub heights: Vec<f64>,
    z_min: f64,
    z_max: f64,
}

impl WallHeightMap {
    /// A checked height field: at least 2 x 2 points, positive spacing, finite heights.
    pub fn new(
        nx: usize,
        ny: usize,
        spacing: [f64; 2],
        origin: [f64; 2],
        heights: Vec<f64>,
    ) -> Result<Self> {
        if nx < 2 || ny < 2 {
            return Err(Error::invalid(
                "height field size nx x ny",
                format!("{nx} x {ny}"),
                "at least 2 x 2 points",
            ));
        }
        crate::error::require_positive("height field dx", spacing[0])?;
        crate::error::require_positive("height field dy", spacing[1])?;
        if heights.len() != nx * ny {
            return Err(Error::invalid(
                "height field heights.len()",
                heights.len(),
                format!("nx * ny = {}", nx * ny),
            ));
        }
        if let Some(k) = heights.iter().position(|h| !h.is_finite()) {
            return Err(Error::invalid(
                format!("height field heights[{k}]"),
                heights[k],
                "a finite height",
            ));
        }
        if origin.iter().any(|o| !o.is_finite()) {
            return Err(Error::invalid(
                "height field origin",
                format!("{origin:?}"),
                "finite",
            ));
        }
        let z_min = heights.iter().cloned().fold(f64::INFINITY, f64::min);
        let z_max = heights.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        Ok(Self {
            nx,
            ny,
            spacing,
            origin,
            heights,
            z_min,
            z_max,
        })
    }

    #[inline]
    fn point(&self, i: usize, j: usize) -> [f64; 3] {
        [
            self.origin[0] + i as f64 * self.spacing[0],
            self.origin[1] + j as f64 * self.spacing[1],
            self.heights[i + self.nx * j],
        ]
    }

    /// The two triangles of cell (i, j) with their global vertex ids.
    #[inline]
    fn cell_triangles(&self, i: usize, j: usize) -> [([u32; 3], [[f64; 3]; 3]); 2] {
        let id = |a: usize, b: usize| (a + self.nx * b) as u32;
        let (p00, p10, p01, p11) = (
            self.point(i, j),
            self.point(i + 1, j),
            self.point(i, j + 1),
            self.point(i + 1, j + 1),
        );
        [
            ([id(i, j), id(i + 1, j), id(i + 1, j + 1)], [p00, p10, p11]),
            ([id(i, j), id(i + 1, j + 1), id(i, j + 1)], [p00, p11, p01]),
        ]
    }

    /// All triangles as a list (for export or for a [`super::WallMesh`]).
    pub fn triangles(&self) -> Vec<[[f64; 3]; 3]> {
        let mut out = Vec::with_capacity(2 * (self.nx - 1) * (self.ny - 1));
        for j in 0..self.ny - 1 {
            for i in 0..self.nx - 1 {
                for (_, v) in self.cell_triangles(i, j) {
                    out.push(v);
                }
            }
        }
        out
    }

    /// Distance from x to the bounding box of the surface (0 inside).
    pub fn bounding_box_distance(&self, x: [f64; 3]) -> f64 {
        let lo = [self.origin[0], self.origin[1], self.z_min];
        let hi = [
            self.origin[0] + (self.nx - 1) as f64 * self.spacing[0],
            self.origin[1] + (self.ny - 1) as f64 * self.spacing[1],
            self.z_max,
        ];
        box_distance(x, lo, hi)
    }

    /// Contacts of a sphere at x within `reach`: only the cells under the sphere's footprint.
    pub fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        if self.bounding_box_distance(x) >= reach {
            return;
        }
        let cell = |v: f64, o: f64, h: f64, n: usize| -> usize {
            let c = ((v - o) / h).floor();
            if c < 0.0 {
                0
            } else {
                (c as usize).min(n - 2)
            }
        };
        let i0 = cell(x[0] - reach, self.origin[0], self.spacing[0], self.nx);
        let i1 = cell(x[0] + reach, self.origin[0], self.spacing[0], self.nx);
        let j0 = cell(x[1] - reach, self.origin[1], self.spacing[1], self.ny);
        let j1 = cell(x[1] + reach, self.origin[1], self.spacing[1], self.ny);
        let mut resolver = Resolver::new();
        for j in j0..=j1 {
            for i in i0..=i1 {
                // cheap z rejection of the cell
                let zs = [
                    self.heights[i + self.nx * j],
                    self.heights[i + 1 + self.nx * j],
                    self.heights[i + self.nx * (j + 1)],
                    self.heights[i + 1 + self.nx * (j + 1)],
                ];
                let zlo = zs.iter().cloned().fold(f64::INFINITY, f64::min);
                let zhi = zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                if x[2] - reach >= zhi || x[2] + reach <= zlo {
                    continue;
                }
                for (ids, v) in self.cell_triangles(i, j) {
                    resolver.add_triangle(x, reach, ids, v);
                }
            }
        }
        resolver.resolve(x, reach, out);
    }
}

impl WallGeometry for WallHeightMap {
    #[inline]
    fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        WallHeightMap::contacts(self, x, reach, out)
    }
    #[inline]
    fn bounding_box_distance(&self, x: [f64; 3]) -> f64 {
        WallHeightMap::bounding_box_distance(self, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::walls::WallMesh;

    /// A flat square of many triangles: exactly one contact anywhere, equal to the plane.
    #[test]
    fn flat_mesh_gives_one_contact_like_a_plane() {
        let n = 8;
        let h = 1e-3;
        let heights = vec![0.0; (n + 1) * (n + 1)];
        let hf = WallHeightMap::new(n + 1, n + 1, [h, h], [0.0, 0.0], heights).unwrap();
        let mesh = WallMesh::new(&hf.triangles()).unwrap();
        for k in 0..200 {
            // include points exactly above vertices and edges
            let x = [
                h * (1.0 + (k % 20) as f64 * 0.25),
                h * (1.0 + (k / 20) as f64 * 0.5),
                0.7 * h,
            ];
            for contacts in [
                {
                    let mut s = ContactSet::default();
                    mesh.contacts(x, h, &mut s);
                    s
                },
                {
                    let mut s = ContactSet::default();
                    hf.contacts(x, h, &mut s);
                    s
                },
            ] {
                assert_eq!(contacts.len, 1, "at {x:?}: {:?}", contacts.as_slice());
                let c = contacts.items[0];
                assert!((c.distance - 0.7 * h).abs() < 1e-15);
                assert!((c.normal[2] - 1.0).abs() < 1e-15);
            }
        }
    }
}
