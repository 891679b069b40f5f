//! Wall time per stage of the step, for every kind of scene (the report of `proppant run`).

use super::Physics;
use crate::dem::DemSystem;

/// Wall seconds one stage of the step took, summed over the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageTime {
    /// The stage, as the seed's Figure 3.1 (or section 3.1.4) names it.
    pub name: &'static str,
    /// Wall seconds [s].
    pub seconds: f64,
}

const fn stage(name: &'static str, seconds: f64) -> StageTime {
    StageTime { name, seconds }
}

/// The DEM's stages (seed section 3.1.1): integration, neighbour lists, pair and wall contacts.
fn dem_stages(dem: &DemSystem) -> [StageTime; 4] {
    let t = dem.timers();
    [
        stage("DEM integrate", t.integrate),
        stage("DEM neighbour lists", t.neighbor),
        stage("DEM pair contacts", t.pair_forces),
        stage("DEM wall contacts", t.wall_forces),
    ]
}

/// The stages of `physics`, in the order the step runs them (`fluid_seconds`: the fluid
/// steps of a fluid-only scene).
pub(super) fn of(physics: &Physics, fluid_seconds: f64) -> Vec<StageTime> {
    match physics {
        Physics::Particles(dem) => dem_stages(dem).to_vec(),
        Physics::Fluid(_) => vec![stage("fluid step", fluid_seconds)],
        Physics::Unresolved(c) => {
            let t = c.coupling().times;
            let mut list = vec![
                stage("fluid solve", t.fluid),
                stage("void fraction", t.void_fraction),
                stage("coupling forces", t.coupling_forces),
            ];
            list.extend(dem_stages(c.dem()));
            list
        }
        Physics::Resolved(r) => {
            let t = r.ib().times();
            let mut list = vec![
                stage("fluid step", t.fluid),
                stage("IB coverage", t.coverage),
                stage("IB imposition", t.imposition),
                stage("projection", t.projection),
                stage("IB forces", t.forces),
            ];
            list.extend(dem_stages(r.dem()));
            list
        }
    }
}
