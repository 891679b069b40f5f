//! The contact rules shared by the triangulated walls ([`super::WallMesh`],
//! [`super::WallHeightMap`]): face / edge / vertex contacts and no double counting across
//! neighbouring triangles.
//!
//! For a sphere centre x, every triangle within reach gives its closest point and the
//! feature it lies on (face interior, an edge, a vertex; Ericson, Real-Time Collision
//! Detection, section 5.1.5). A face contact always counts. An edge contact counts only
//! when every triangle sharing that edge reports the same edge (x lies in the edge's
//! Voronoi region, i.e. the sphere touches a convex ridge), a vertex contact only when every
//! triangle sharing the vertex reports that vertex. Shared features are counted once,
//! and contacts at the same point (a centre exactly above a shared edge) are merged. On a
//! flat surface made of many triangles this gives exactly one contact, identical to the
//! analytic plane.

use super::{ContactSet, SurfaceContact};
use crate::dem::vec3::{dot, norm, scale, sub};

/// The feature of a triangle a closest point lies on (global vertex ids).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Feature {
    Face,
    Edge(u32, u32),
    Vertex(u32),
}

/// Closest point of triangle (a, b, c) to p and its feature (local indices 0, 1, 2).
#[inline]
pub(super) fn closest_point_on_triangle(
    p: [f64; 3],
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
) -> ([f64; 3], u8) {
    // feature codes: 0 face, 1..=3 vertex a, b, c, 4 edge ab, 5 edge bc, 6 edge ca
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, 1);
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, 2);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return ([a[0] + v * ab[0], a[1] + v * ab[1], a[2] + v * ab[2]], 4);
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, 3);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return ([a[0] + w * ac[0], a[1] + w * ac[1], a[2] + w * ac[2]], 6);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        let bc = sub(c, b);
        return ([b[0] + w * bc[0], b[1] + w * bc[1], b[2] + w * bc[2]], 5);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (
        [
            a[0] + ab[0] * v + ac[0] * w,
            a[1] + ab[1] * v + ac[1] * w,
            a[2] + ab[2] * v + ac[2] * w,
        ],
        0,
    )
}

pub(super) const MAX_CANDIDATES: usize = 48;

/// One triangle's closest point within reach.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    ids: [u32; 3],
    feature: Feature,
    point: [f64; 3],
    distance: f64,
}

/// Collects candidates, then applies the face / edge / vertex rules.
pub(super) struct Resolver {
    len: usize,
    items: [Candidate; MAX_CANDIDATES],
}

impl Resolver {
    pub(super) fn new() -> Self {
        Self {
            len: 0,
            items: [Candidate {
                ids: [0; 3],
                feature: Feature::Face,
                point: [0.0; 3],
                distance: 0.0,
            }; MAX_CANDIDATES],
        }
    }

    #[inline]
    pub(super) fn add_triangle(
        &mut self,
        x: [f64; 3],
        reach: f64,
        ids: [u32; 3],
        v: [[f64; 3]; 3],
    ) {
        let (point, code) = closest_point_on_triangle(x, v[0], v[1], v[2]);
        let d = norm(sub(x, point));
        if !(d < reach && d > 0.0) || self.len >= MAX_CANDIDATES {
            return;
        }
        let feature = match code {
            0 => Feature::Face,
            1..=3 => Feature::Vertex(ids[code as usize - 1]),
            4 => edge(ids[0], ids[1]),
            5 => edge(ids[1], ids[2]),
            _ => edge(ids[2], ids[0]),
        };
        self.items[self.len] = Candidate {
            ids,
            feature,
            point,
            distance: d,
        };
        self.len += 1;
    }

    pub(super) fn resolve(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        let items = &self.items[..self.len];
        let mut accepted: [usize; MAX_CANDIDATES] = [0; MAX_CANDIDATES];
        let mut n_accepted = 0;
        for (k, c) in items.iter().enumerate() {
            let genuine = match c.feature {
                Feature::Face => true,
                Feature::Edge(a, b) => items
                    .iter()
                    .filter(|o| o.ids.contains(&a) && o.ids.contains(&b))
                    .all(|o| o.feature == c.feature),
                Feature::Vertex(v) => items
                    .iter()
                    .filter(|o| o.ids.contains(&v))
                    .all(|o| o.feature == c.feature),
            };
            if !genuine {
                continue;
            }
            // count a shared feature, or the same point, once
            let tol = 1e-9 * reach;
            let duplicate = accepted[..n_accepted].iter().any(|&a| {
                let o = &items[a];
                (o.feature == c.feature && c.feature != Feature::Face)
                    || norm(sub(o.point, c.point)) <= tol
            });
            if !duplicate {
                accepted[n_accepted] = k;
                n_accepted += 1;
            }
        }
        for &k in &accepted[..n_accepted] {
            let c = &items[k];
            out.push(SurfaceContact {
                point: c.point,
                normal: scale(sub(x, c.point), 1.0 / c.distance),
                distance: c.distance,
            });
        }
    }
}

#[inline]
pub(super) fn edge(a: u32, b: u32) -> Feature {
    if a < b {
        Feature::Edge(a, b)
    } else {
        Feature::Edge(b, a)
    }
}

pub(super) fn box_distance(x: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    let mut d2 = 0.0;
    for a in 0..3 {
        let d = (lo[a] - x[a]).max(0.0).max(x[a] - hi[a]);
        d2 += d * d;
    }
    d2.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::vec3::{norm, sub};

    #[test]
    fn closest_point_regions() {
        let (a, b, c) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let (q, code) = closest_point_on_triangle([0.2, 0.2, 1.0], a, b, c);
        assert_eq!(code, 0);
        assert!(norm(sub(q, [0.2, 0.2, 0.0])) < 1e-15);
        assert_eq!(closest_point_on_triangle([-1.0, -1.0, 1.0], a, b, c).1, 1);
        assert_eq!(
            closest_point_on_triangle([0.5, -1.0, 1.0], a, b, c),
            ([0.5, 0.0, 0.0], 4)
        );
        assert_eq!(closest_point_on_triangle([1.0, 1.0, 0.0], a, b, c).1, 5);
        assert_eq!(closest_point_on_triangle([-1.0, 0.5, 0.0], a, b, c).1, 6);
    }
}
