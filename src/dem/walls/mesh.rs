//! A wall made of arbitrary triangles ([`WallMesh`], e.g. from an STL file): triangles
//! binned on a uniform grid for the lookup, contacts by the face / edge / vertex rules of
//! [`super::triangle`].

use super::triangle::{box_distance, Resolver, MAX_CANDIDATES};
use super::{ContactSet, WallGeometry};
use crate::dem::vec3::{cross, norm, sub};
use crate::{Error, Result};
use std::collections::HashMap;

/// A wall made of arbitrary triangles (vertices shared by equal coordinates are welded).
#[derive(Debug, Clone)]
pub struct WallMesh {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    lo: [f64; 3],
    hi: [f64; 3],
    bin_size: f64,
    bins_n: [usize; 3],
    bin_start: Vec<u32>,
    bin_triangles: Vec<u32>,
}

impl WallMesh {
    /// A mesh from a list of triangles `[[x, y, z]; 3]`; refuses non-finite or degenerate
    /// (zero-area) triangles, naming the triangle.
    pub fn new(triangles: &[[[f64; 3]; 3]]) -> Result<Self> {
        if triangles.is_empty() {
            return Err(Error::invalid("mesh triangles", 0, "at least one triangle"));
        }
        let mut index: HashMap<[u64; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let mut tris = Vec::with_capacity(triangles.len());
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut edge_sum = 0.0;
        for (t, tri) in triangles.iter().enumerate() {
            if tri.iter().flatten().any(|c| !c.is_finite()) {
                return Err(Error::invalid(
                    format!("mesh triangle {t}"),
                    format!("{tri:?}"),
                    "finite coordinates",
                ));
            }
            let area2 = norm(cross(sub(tri[1], tri[0]), sub(tri[2], tri[0])));
            let longest = (0..3)
                .map(|k| norm(sub(tri[(k + 1) % 3], tri[k])))
                .fold(0.0, f64::max);
            if area2.is_nan() || area2 <= 1e-12 * longest * longest {
                return Err(Error::invalid(
                    format!("mesh triangle {t}"),
                    format!("{tri:?}"),
                    "a triangle with non-zero area",
                ));
            }
            edge_sum += longest;
            let mut ids = [0u32; 3];
            for k in 0..3 {
                let key = tri[k].map(|c| (c + 0.0).to_bits());
                let next = vertices.len() as u32;
                let id = *index.entry(key).or_insert_with(|| {
                    vertices.push(tri[k]);
                    next
                });
                ids[k] = id;
                for a in 0..3 {
                    lo[a] = lo[a].min(tri[k][a]);
                    hi[a] = hi[a].max(tri[k][a]);
                }
            }
            tris.push(ids);
        }
        let mean_edge = edge_sum / triangles.len() as f64;
        let extent = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        // bins about one mean edge wide, but no more bins in all than a few per triangle
        // (a sparse mesh, e.g. two small triangles far apart, would otherwise ask for a
        // huge empty grid)
        let max_bins = (8 * triangles.len()).max(64);
        let count = |size: f64| -> [usize; 3] {
            std::array::from_fn(|a| (((hi[a] - lo[a]) / size).floor() as usize + 1).min(1024))
        };
        let mut bin_size = mean_edge.max(extent / 256.0).max(f64::MIN_POSITIVE);
        let mut bins_n = count(bin_size);
        while bins_n.iter().product::<usize>() > max_bins {
            bin_size *= 1.25;
            bins_n = count(bin_size);
        }
        let mut mesh = Self {
            vertices,
            triangles: tris,
            lo,
            hi,
            bin_size,
            bins_n,
            bin_start: Vec::new(),
            bin_triangles: Vec::new(),
        };
        mesh.build_bins();
        Ok(mesh)
    }

    fn bin_range(&self, lo: [f64; 3], hi: [f64; 3]) -> [[usize; 2]; 3] {
        let mut r = [[0usize; 2]; 3];
        for a in 0..3 {
            let f = |v: f64| -> usize {
                let c = ((v - self.lo[a]) / self.bin_size).floor();
                if c < 0.0 {
                    0
                } else {
                    (c as usize).min(self.bins_n[a] - 1)
                }
            };
            r[a] = [f(lo[a]), f(hi[a])];
        }
        r
    }

    fn build_bins(&mut self) {
        let n_bins = self.bins_n[0] * self.bins_n[1] * self.bins_n[2];
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n_bins];
        for (t, ids) in self.triangles.iter().enumerate() {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for &id in ids {
                let v = self.vertices[id as usize];
                for a in 0..3 {
                    lo[a] = lo[a].min(v[a]);
                    hi[a] = hi[a].max(v[a]);
                }
            }
            let r = self.bin_range(lo, hi);
            for k in r[2][0]..=r[2][1] {
                for j in r[1][0]..=r[1][1] {
                    for i in r[0][0]..=r[0][1] {
                        lists[i + self.bins_n[0] * (j + self.bins_n[1] * k)].push(t as u32);
                    }
                }
            }
        }
        self.bin_start = Vec::with_capacity(n_bins + 1);
        self.bin_start.push(0);
        for l in &lists {
            self.bin_triangles.extend_from_slice(l);
            self.bin_start.push(self.bin_triangles.len() as u32);
        }
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Distance from x to the mesh's bounding box (0 inside).
    pub fn bounding_box_distance(&self, x: [f64; 3]) -> f64 {
        box_distance(x, self.lo, self.hi)
    }

    /// Contacts of a sphere at x within `reach` (see the module rules).
    pub fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        if self.bounding_box_distance(x) >= reach {
            return;
        }
        let r = self.bin_range(
            [x[0] - reach, x[1] - reach, x[2] - reach],
            [x[0] + reach, x[1] + reach, x[2] + reach],
        );
        let mut seen = [u32::MAX; MAX_CANDIDATES * 4];
        let mut n_seen = 0;
        let mut resolver = Resolver::new();
        for k in r[2][0]..=r[2][1] {
            for j in r[1][0]..=r[1][1] {
                for i in r[0][0]..=r[0][1] {
                    let b = i + self.bins_n[0] * (j + self.bins_n[1] * k);
                    for &t in &self.bin_triangles
                        [self.bin_start[b] as usize..self.bin_start[b + 1] as usize]
                    {
                        if seen[..n_seen].contains(&t) {
                            continue;
                        }
                        if n_seen < seen.len() {
                            seen[n_seen] = t;
                            n_seen += 1;
                        }
                        let ids = self.triangles[t as usize];
                        let v = ids.map(|id| self.vertices[id as usize]);
                        resolver.add_triangle(x, reach, ids, v);
                    }
                }
            }
        }
        resolver.resolve(x, reach, out);
    }
}

impl WallGeometry for WallMesh {
    #[inline]
    fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        WallMesh::contacts(self, x, reach, out)
    }
    #[inline]
    fn bounding_box_distance(&self, x: [f64; 3]) -> f64 {
        WallMesh::bounding_box_distance(self, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sparse mesh (two 1 mm triangles 1 m apart) gets a small bin grid, and both
    /// triangles are still found.
    #[test]
    fn sparse_mesh_bins_stay_small() {
        let h = 1e-3;
        let tri = |x0: f64| [[x0, 0.0, 0.0], [x0 + h, 0.0, 0.0], [x0, h, 0.0]];
        let mesh = WallMesh::new(&[tri(0.0), tri(1.0)]).unwrap();
        let bins: usize = mesh.bins_n.iter().product();
        assert!(bins <= 64, "{bins} bins for 2 triangles");
        for x0 in [0.0, 1.0] {
            let mut set = ContactSet::default();
            mesh.contacts([x0 + 0.2 * h, 0.2 * h, 0.1 * h], 0.2 * h, &mut set);
            assert_eq!(set.len, 1, "triangle at x = {x0}");
        }
    }

    /// A convex ridge: a sphere above the ridge line touches the edge once; in a valley
    /// it touches both faces.
    #[test]
    fn ridge_edge_and_valley_faces() {
        // ridge along y at x = 1: z = 1 - |x - 1|
        let tris_ridge = vec![
            [[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 2.0, 1.0]],
            [[0.0, 0.0, 0.0], [1.0, 2.0, 1.0], [0.0, 2.0, 0.0]],
            [[1.0, 0.0, 1.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0]],
            [[1.0, 0.0, 1.0], [2.0, 2.0, 0.0], [1.0, 2.0, 1.0]],
        ];
        let ridge = WallMesh::new(&tris_ridge).unwrap();
        let mut s = ContactSet::default();
        ridge.contacts([1.0, 1.0, 1.5], 0.6, &mut s);
        assert_eq!(s.len, 1);
        assert!(
            (s.items[0].distance - 0.5).abs() < 1e-12 && (s.items[0].normal[2] - 1.0).abs() < 1e-12
        );
        // valley: flip z
        let tris_valley: Vec<_> = tris_ridge
            .iter()
            .map(|t| t.map(|v| [v[0], v[1], -v[2]]))
            .collect();
        let valley = WallMesh::new(&tris_valley).unwrap();
        let mut s = ContactSet::default();
        valley.contacts([1.0, 1.0, -0.5], 0.8, &mut s);
        assert_eq!(s.len, 2, "{:?}", s.as_slice());
        let d = 0.5 / 2f64.sqrt();
        for c in s.as_slice() {
            assert!((c.distance - d).abs() < 1e-12);
        }
    }

    #[test]
    fn degenerate_triangle_is_refused() {
        let e = WallMesh::new(&[[[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]]).unwrap_err();
        assert!(e.to_string().contains("triangle 0"));
    }
}
