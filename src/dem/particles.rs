//! Particles as a structure of arrays: every per-particle quantity is one
//! public `Vec`, index `i` is particle `i`; `id` is stable across removals.

/// Moment of inertia factor of a solid sphere, I = 2/5 m r^2.
pub const SPHERE_INERTIA_FACTOR: f64 = 0.4;

/// All particles of a DEM system.
#[derive(Debug, Clone, Default)]
pub struct Particles {
    /// Centre position [m]. The step moves it; after moving particles by hand call
    /// `DemSystem::rebuild_neighbors` (the contact lists trust the step's travel bound).
    pub position: Vec<[f64; 3]>,
    /// Translational velocity [m/s].
    pub velocity: Vec<[f64; 3]>,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vec<[f64; 3]>,
    /// Total force of the last force evaluation (contacts + gravity + external) [N].
    pub force: Vec<[f64; 3]>,
    /// Total torque of the last force evaluation [N m].
    pub torque: Vec<[f64; 3]>,
    /// Coupling hook: force added at every DEM step (held by the coupling over its interval) [N].
    pub external_force: Vec<[f64; 3]>,
    /// Coupling hook: torque added at every DEM step [N m].
    pub external_torque: Vec<[f64; 3]>,
    /// Coupling hook: linear drag coefficient beta [kg/s]; every DEM step adds -beta v,
    /// v the particle's velocity at the force evaluation (the semi-implicit exchange holds
    /// beta u_f in `external_force`, so the particle sees beta (u_f - v) at every step).
    pub external_drag: Vec<f64>,
    /// Radius [m] (polydisperse allowed).
    pub radius: Vec<f64>,
    /// Mass [kg].
    pub mass: Vec<f64>,
    /// Moment of inertia [kg m^2].
    pub inertia: Vec<f64>,
    /// Material id (index into the system's `MaterialTable`).
    pub material: Vec<u16>,
    /// Stable identifier, never reused.
    pub id: Vec<u64>,
    /// Fixed / prescribed-motion particles: not integrated (velocity and angular velocity
    /// stay as set; the position moves with the prescribed velocity); infinite mass in contacts.
    pub fixed: Vec<bool>,
    pub(crate) next_id: u64,
}

/// One particle to add.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleInit {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub angular_velocity: [f64; 3],
    pub radius: f64,
    pub material: u16,
    pub fixed: bool,
}

impl ParticleInit {
    /// A free sphere at rest.
    pub fn at(position: [f64; 3], radius: f64, material: u16) -> Self {
        Self {
            position,
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
            radius,
            material,
            fixed: false,
        }
    }

    pub fn with_velocity(mut self, velocity: [f64; 3]) -> Self {
        self.velocity = velocity;
        self
    }

    pub fn with_angular_velocity(mut self, angular_velocity: [f64; 3]) -> Self {
        self.angular_velocity = angular_velocity;
        self
    }

    pub fn fixed(mut self) -> Self {
        self.fixed = true;
        self
    }
}

impl Particles {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Append a sphere of the given density; returns its id. Inputs are checked by the caller
    /// ([`crate::dem::DemSystem::add_particle`]).
    pub(crate) fn push_sphere(&mut self, p: &ParticleInit, density: f64) -> u64 {
        let volume = 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3);
        let mass = density * volume;
        let id = self.next_id;
        self.next_id += 1;
        self.position.push(p.position);
        self.velocity.push(p.velocity);
        self.angular_velocity.push(p.angular_velocity);
        self.force.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.external_force.push([0.0; 3]);
        self.external_torque.push([0.0; 3]);
        self.external_drag.push(0.0);
        self.radius.push(p.radius);
        self.mass.push(mass);
        self.inertia
            .push(SPHERE_INERTIA_FACTOR * mass * p.radius * p.radius);
        self.material.push(p.material);
        self.id.push(id);
        self.fixed.push(p.fixed);
        id
    }

    /// A copy of the quantities the time-step guard needs (radius, mass, material, velocity).
    pub(crate) fn clone_shape(&self) -> Particles {
        Particles {
            position: self.position.clone(),
            velocity: self.velocity.clone(),
            radius: self.radius.clone(),
            mass: self.mass.clone(),
            material: self.material.clone(),
            ..Default::default()
        }
    }

    /// Index of the particle with stable id `id` (linear search).
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.id.iter().position(|&x| x == id)
    }

    /// Keep particles where `keep[i]`, preserving order; returns old -> new index map
    /// (`u32::MAX` for removed).
    pub(crate) fn retain(&mut self, keep: &[bool]) -> Vec<u32> {
        let mut map = vec![u32::MAX; self.len()];
        let mut next = 0u32;
        for (i, &k) in keep.iter().enumerate() {
            if k {
                map[i] = next;
                next += 1;
            }
        }
        fn compact<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut w = 0;
            for r in 0..v.len() {
                if keep[r] {
                    v[w] = v[r];
                    w += 1;
                }
            }
            v.truncate(w);
        }
        compact(&mut self.position, keep);
        compact(&mut self.velocity, keep);
        compact(&mut self.angular_velocity, keep);
        compact(&mut self.force, keep);
        compact(&mut self.torque, keep);
        compact(&mut self.external_force, keep);
        compact(&mut self.external_torque, keep);
        compact(&mut self.external_drag, keep);
        compact(&mut self.radius, keep);
        compact(&mut self.mass, keep);
        compact(&mut self.inertia, keep);
        compact(&mut self.material, keep);
        compact(&mut self.id, keep);
        compact(&mut self.fixed, keep);
        map
    }

    /// Reorder the particles: particle k becomes the old particle `order[k]` (`order` is a
    /// permutation of 0..len; checked by the caller). Ids go with their particles.
    pub(crate) fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let old = std::mem::take(v);
            *v = order.iter().map(|&k| old[k as usize]).collect();
        }
        apply(&mut self.position, order);
        apply(&mut self.velocity, order);
        apply(&mut self.angular_velocity, order);
        apply(&mut self.force, order);
        apply(&mut self.torque, order);
        apply(&mut self.external_force, order);
        apply(&mut self.external_torque, order);
        apply(&mut self.external_drag, order);
        apply(&mut self.radius, order);
        apply(&mut self.mass, order);
        apply(&mut self.inertia, order);
        apply(&mut self.material, order);
        apply(&mut self.id, order);
        apply(&mut self.fixed, order);
    }

    /// Total translational kinetic energy sum 1/2 m v^2 [J] (fixed particles excluded).
    pub fn kinetic_energy_translational(&self) -> f64 {
        (0..self.len())
            .filter(|&i| !self.fixed[i])
            .map(|i| {
                let v = self.velocity[i];
                0.5 * self.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            })
            .sum()
    }

    /// Total rotational kinetic energy sum 1/2 I w^2 [J] (fixed particles excluded).
    pub fn kinetic_energy_rotational(&self) -> f64 {
        (0..self.len())
            .filter(|&i| !self.fixed[i])
            .map(|i| {
                let w = self.angular_velocity[i];
                0.5 * self.inertia[i] * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
            })
            .sum()
    }

    /// Total linear momentum sum m v [kg m/s].
    pub fn linear_momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for i in 0..self.len() {
            for (d, pd) in p.iter_mut().enumerate() {
                *pd += self.mass[i] * self.velocity[i][d];
            }
        }
        p
    }

    /// Total angular momentum about the origin: sum (x × m v + I w) [kg m^2/s].
    pub fn angular_momentum(&self) -> [f64; 3] {
        let mut l = [0.0; 3];
        for i in 0..self.len() {
            let x = self.position[i];
            let mv = super::vec3::scale(self.velocity[i], self.mass[i]);
            let orbital = super::vec3::cross(x, mv);
            let spin = super::vec3::scale(self.angular_velocity[i], self.inertia[i]);
            for d in 0..3 {
                l[d] += orbital[d] + spin[d];
            }
        }
        l
    }
}
