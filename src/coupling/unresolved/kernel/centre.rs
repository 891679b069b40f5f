//! The centre scheme (CFDEMcoupling's `centre` void-fraction model): the whole particle
//! volume goes to the cell holding its centre.

use super::{CouplingDomain, ParticleStencils, VoidFractionKernel};

/// The centre scheme (scene name `centre`). A centre outside a non-periodic side is
/// counted in the nearest edge cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Centre;

impl VoidFractionKernel for Centre {
    #[inline]
    fn push_weights(
        &self,
        stencils: &mut ParticleStencils,
        _domain: &CouplingDomain,
        _x: [f64; 3],
        _r: f64,
        centre_cell: usize,
    ) {
        stencils.cell.push(centre_cell);
        stencils.weight.push(1.0);
    }
}
