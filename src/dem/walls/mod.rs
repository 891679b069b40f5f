//! Wall geometries as a family, one file each behind [`WallGeometry`] (contacts of a
//! sphere and a cheap bounding distance): [`PlaneWall`] (`plane.rs`), [`WallMesh`]
//! (`mesh.rs`, arbitrary triangles), [`WallHeightMap`] (`height_map.rs`, a regular grid);
//! the two triangulated ones share the contact rules of `triangle.rs`. [`WallShape`] is
//! the one list of them. A [`Wall`] is a shape with a material and a prescribed
//! translational velocity; its material enters the contact law like a particle's with
//! R* = r, m* = m.
//!
//! Adding a geometry: a new file implementing [`WallGeometry`], and one variant of
//! [`WallShape`] with its arm in `impl WallGeometry for WallShape` (a wall reaching more
//! than one contact at a time gets [`MAX_WALL_CONTACTS`] history slots, see
//! [`WallShape::contact_capacity`]).

pub mod height_map;
pub mod mesh;
pub mod plane;
mod triangle;

pub use height_map::WallHeightMap;
pub use mesh::WallMesh;
pub use plane::PlaneWall;

use super::vec3::add;

/// At most this many simultaneous contacts of one particle with one wall (a sphere in
/// a valley of a rough height field touches several faces).
pub const MAX_WALL_CONTACTS: usize = 6;

/// One contact of a sphere with a wall surface.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SurfaceContact {
    /// Closest point on the wall [m].
    pub point: [f64; 3],
    /// Unit normal from the wall point to the sphere centre.
    pub normal: [f64; 3],
    /// Distance centre - wall point [m].
    pub distance: f64,
}

/// Fixed-capacity list of surface contacts (no allocation in the force loop).
#[derive(Debug, Clone, Copy, Default)]
pub struct ContactSet {
    pub len: usize,
    pub items: [SurfaceContact; MAX_WALL_CONTACTS],
}

impl ContactSet {
    #[inline]
    pub fn push(&mut self, c: SurfaceContact) {
        if self.len < MAX_WALL_CONTACTS {
            self.items[self.len] = c;
            self.len += 1;
        }
    }
    pub fn as_slice(&self) -> &[SurfaceContact] {
        &self.items[..self.len]
    }
}

/// The geometry of a wall surface, in the wall's own frame (at zero displacement).
pub trait WallGeometry {
    /// Contacts of a sphere centred at `x` within `reach` of the surface, pushed to `out`.
    fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet);
    /// A cheap lower bound of the distance from `x` to the surface (a bounding box's
    /// distance; a plane's own distance), for the neighbour lists.
    fn bounding_box_distance(&self, x: [f64; 3]) -> f64;
}

/// The one list of wall geometries.
#[derive(Debug, Clone)]
pub enum WallShape {
    Plane(PlaneWall),
    Mesh(WallMesh),
    HeightMap(WallHeightMap),
}

impl WallShape {
    /// Contact history slots per particle near this wall: 1 for a plane (one contact at
    /// most), [`MAX_WALL_CONTACTS`] for the triangulated walls.
    pub fn contact_capacity(&self) -> usize {
        match self {
            WallShape::Plane(_) => 1,
            _ => MAX_WALL_CONTACTS,
        }
    }
}

/// Static dispatch to the geometry (the one `match` over the list).
impl WallGeometry for WallShape {
    #[inline]
    fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        match self {
            WallShape::Plane(p) => p.contacts(x, reach, out),
            WallShape::Mesh(m) => m.contacts(x, reach, out),
            WallShape::HeightMap(h) => h.contacts(x, reach, out),
        }
    }

    #[inline]
    fn bounding_box_distance(&self, x: [f64; 3]) -> f64 {
        match self {
            WallShape::Plane(p) => WallGeometry::bounding_box_distance(p, x),
            WallShape::Mesh(m) => m.bounding_box_distance(x),
            WallShape::HeightMap(h) => h.bounding_box_distance(x),
        }
    }
}

/// A wall with its material and prescribed motion.
#[derive(Debug, Clone)]
pub struct Wall {
    pub shape: WallShape,
    /// Material id in the system's material table.
    pub material: u16,
    /// Prescribed translational velocity [m/s]; the wall moves by velocity * dt each step.
    pub velocity: [f64; 3],
    /// Total displacement since creation [m] (the shape is stored at zero displacement).
    pub displacement: [f64; 3],
}

impl Wall {
    pub fn new(shape: WallShape, material: u16) -> Self {
        Self {
            shape,
            material,
            velocity: [0.0; 3],
            displacement: [0.0; 3],
        }
    }

    pub fn moving(mut self, velocity: [f64; 3]) -> Self {
        self.velocity = velocity;
        self
    }

    /// Contacts of a sphere (centre x, radius r) within `reach` of the surface.
    #[inline]
    pub fn contacts(&self, x: [f64; 3], reach: f64, out: &mut ContactSet) {
        out.len = 0;
        let local = super::vec3::sub(x, self.displacement);
        self.shape.contacts(local, reach, out);
        for c in &mut out.items[..out.len] {
            c.point = add(c.point, self.displacement);
        }
    }

    /// Is the sphere possibly within `reach` of this wall (cheap, conservative)?
    #[inline]
    pub fn is_near(&self, x: [f64; 3], reach: f64) -> bool {
        let local = super::vec3::sub(x, self.displacement);
        self.shape.bounding_box_distance(local) < reach
    }
}
