//! Discrete element method (seed section 3.1.1, eqs 3.1-3.6): spheres with Hertz-Mindlin
//! (or linear spring-dashpot) contacts, walls, boundaries,
//! insertion, cell-list Verlet neighbour search, velocity-Verlet integration, a
//! Rayleigh/Hertz time-step guard and fault detection.
//!
//! Coupling hooks: [`Particles::external_force`] and [`Particles::external_torque`] are
//! added at every step, and [`Particles::external_drag`]'s -beta v with the step's velocity; [`Particles::fixed`] marks prescribed-motion particles;
//! [`Particles::id`] is stable across removals.
//!
//! Layout: state apart from stages. [`state`] holds the [`DemSystem`] (particles, walls,
//! domain, factories and the buffers kept between steps), [`parameters`] its knobs,
//! [`step`] one file per stage of [`DemSystem::step`], `checkpoint` its save and restore.
//!
//! One step ([`DemSystem::step`]) is LIGGGHTS' `fix nve/sphere` order: half kick with the
//! last forces, drift, wall motion, boundaries (reflect / destroy), neighbour-list rebuild
//! when a particle moved more than half the skin, forces (pairs, walls, gravity, external
//! hook), half kick, fault check. [`DampingVelocity::HalfStep`] reproduces LIGGGHTS 3.8
//! (same final kinetic energy to 7 digits after 1000 steps of the 50 000-sphere lattice
//! scene); the default [`DampingVelocity::Predicted`] keeps the realised restitution
//! within 0.1 % at the default time step (see the dem-contact benchmark).
//!
//! Walls: [`PlaneWall`], [`WallMesh`] (from `&[[[f64; 3]; 3]]`), [`WallHeightMap`]
//! (regular grid, fast cell lookup), each with a material and a prescribed velocity.
//!
//! ```no_run
//! use proppant::dem::*;
//! let mat = Material::new(2600.0, 5e6, 0.3).unwrap();
//! let table = MaterialTable::single(mat, Interaction::new(0.5, 0.6, 0.0).unwrap());
//! let domain = Domain::open([0.0; 3], [0.01; 3]).unwrap();
//! let mut sys = DemSystem::new(table, domain, DemParameters::default()).unwrap();
//! sys.add_wall(Wall::new(WallShape::Plane(PlaneWall::new([0.0; 3], [0.0, 0.0, 1.0]).unwrap()), 0)).unwrap();
//! sys.add_particle(ParticleInit::at([0.005, 0.005, 0.001], 2.5e-4, 0)).unwrap();
//! sys.run(1000).unwrap();
//! ```

mod checkpoint;
pub mod contact;
pub mod domain;
pub mod insertion;
pub mod material;
pub mod neighbor;
pub mod parameters;
pub mod particles;
pub mod state;
pub mod step;
pub mod timestep;
pub mod vec3;
pub mod walls;

pub use contact::{ContactModel, RollingResistance};
pub use domain::{Boundary, Domain};
pub use insertion::Factory;
pub use material::{Interaction, Material, MaterialTable, PairCoefficients};
pub use neighbor::NeighborList;
pub use parameters::{DampingVelocity, DemParameters, TimeStep, SCENE_SORT_INTERVAL};
pub use particles::{ParticleInit, Particles};
pub use state::{DemSystem, StageTimers};
pub use step::time_step::{COUPLED_OVERSHOOT_LIMIT, COUPLED_SPEED_HEADROOM};
pub use timestep::{hertz_time, rayleigh_time, TimeStepLimits};
pub use walls::{PlaneWall, Wall, WallGeometry, WallHeightMap, WallMesh, WallShape};
