//! proppant: CFD-DEM for proppant slurries flowing and settling in smooth and rough rock
//! fractures, after Yamashiro (2021).
//!
//! A scene file ([`scene::Scene`], TOML) names the physics a run needs; [`scene::build()`]
//! turns it into one [`simulation::Simulation`] holding exactly that solver state (a
//! [`dem::DemSystem`], a [`fluid::FluidSolver`], and the unresolved or resolved coupling
//! between them), whose `step()` is the one driver of every kind of scene; and
//! [`scene::run_scene`] steps it and writes what the run produces (`series.csv`,
//! `stages.csv`, VTK, checkpoints). Data flows one way: scene
//! -> state -> step -> outputs. The solvers keep their state apart from their stages
//! (`dem::step`, `fluid::step`); model families (contact laws, wall geometries, suspension
//! drag laws, void-fraction schemes, IB forcings) are one file each behind a trait
//! (`docs/EXTENDING.md`). The V&V suite is the separate `proppant-validation` crate.

pub mod analysis;
pub mod correlations;
pub mod coupling;
pub mod dem;
pub mod error;
pub mod fluid;
pub mod io;
pub mod scene;
pub mod simulation;
pub mod surface;
pub mod sweep;

pub use error::{Error, Result};
