//! proppant: CFD-DEM for proppant slurries flowing and settling in smooth and
//! rough rock fractures, after Yamashiro (2021). See DESIGN notes in README.md.
//!
//! Data flows one way: scene -> state -> step -> observers -> report.

pub mod analysis;
pub mod correlations;
pub mod coupling;
pub mod dem;
pub mod error;
pub mod fluid;
pub mod io;
pub mod scene;
pub mod surface;

pub use error::{Error, Result};
