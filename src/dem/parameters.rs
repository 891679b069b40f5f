//! The numerical knobs of a DEM step: [`DemParameters`] (one struct, every field with
//! its documented default), how the time step is chosen ([`TimeStep`]) and which velocity
//! the contact damping sees ([`DampingVelocity`]). Build one with struct-update syntax,
//! `DemParameters { time_step: TimeStep::Fixed(1e-6), ..Default::default() }`, and pass
//! it to [`crate::dem::DemSystem::new`], which validates it.

use super::contact::{ContactLaw, ContactModel, RollingResistance};
use crate::{Error, Result};

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum TimeStep {
    /// A given step [s], refused when above the guard's limit.
    Fixed(f64),
    /// The guard's limit, re-evaluated every `guard_interval` steps.
    Auto,
}

/// Which velocity the damping terms of the contact law see.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DampingVelocity {
    /// The half-step velocity v(n+1/2), exactly as LIGGGHTS 3.8 (`fix nve/sphere` then
    /// pair forces): the realised restitution converges to first order in dt.
    HalfStep,
    /// The predicted velocity v(n+1/2) + dt/2 a(n) for the damping terms, and the normal
    /// damping impulse integrated exactly over a window of one step (see
    /// [`crate::dem::contact::evaluate`]): e stays accurate at coarse steps (beyond LIGGGHTS).
    Predicted,
}

/// Every numerical knob of a DEM step, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DemParameters {
    /// Gravitational acceleration [m/s^2]. Default (0, 0, -9.81).
    pub gravity: [f64; 3],
    pub contact_model: ContactModel,
    pub rolling_resistance: RollingResistance,
    /// Default [`DampingVelocity::Predicted`]; `HalfStep` reproduces LIGGGHTS exactly.
    pub damping_velocity: DampingVelocity,
    pub time_step: TimeStep,
    /// Largest allowed dt as a fraction of the Rayleigh time. Default 0.2 (seed section 7.2.2).
    pub rayleigh_fraction: f64,
    /// Largest allowed dt as a fraction of the contact law's impact duration (the Hertz time
    /// for Hertz-Mindlin, [`crate::dem::contact::ContactLaw::contact_time`]). Default 0.02: the seed (section
    /// 7.2.2) used 5 %; at 2 % the realised restitution is within 0.1 % of the requested
    /// one for every e >= 0.051 with the default damping scheme (dem-contact benchmark).
    pub hertz_fraction: f64,
    /// Characteristic impact speed for the Hertz time [m/s]; the guard uses
    /// max(this, 2 max |v|) (LIGGGHTS uses 2 v_max). Default 0.
    pub impact_speed: f64,
    /// Verlet skin [m]; None = 0.5 x the largest particle radius... set at first step.
    pub skin: Option<f64>,
    /// Steps between re-evaluations of the time-step guard. Default 100.
    pub guard_interval: u64,
    /// Largest overlap allowed between particles (or with a wall) when a run starts,
    /// as a fraction of the effective radius R*. Default 0.05.
    pub max_initial_overlap: f64,
}

impl Default for DemParameters {
    fn default() -> Self {
        Self {
            gravity: [0.0, 0.0, -9.81],
            contact_model: ContactModel::HertzMindlin,
            rolling_resistance: RollingResistance::Off,
            damping_velocity: DampingVelocity::Predicted,
            time_step: TimeStep::Auto,
            rayleigh_fraction: 0.2,
            hertz_fraction: 0.02,
            impact_speed: 0.0,
            skin: None,
            guard_interval: 100,
            max_initial_overlap: 0.05,
        }
    }
}

impl DemParameters {
    /// Check every knob; a refused value is named with its allowed range.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("dem.rayleigh_fraction", self.rayleigh_fraction),
            ("dem.hertz_fraction", self.hertz_fraction),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(Error::invalid(name, v, "(0, 1]"));
            }
        }
        if !(self.impact_speed.is_finite() && self.impact_speed >= 0.0) {
            return Err(Error::invalid(
                "dem.impact_speed",
                self.impact_speed,
                "[0, inf)",
            ));
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::invalid(
                "dem.gravity",
                format!("{:?}", self.gravity),
                "finite components",
            ));
        }
        if let Some(s) = self.skin {
            crate::error::require_positive("dem.skin", s)?;
        }
        if !(self.max_initial_overlap.is_finite() && self.max_initial_overlap >= 0.0) {
            return Err(Error::invalid(
                "dem.max_initial_overlap",
                self.max_initial_overlap,
                "[0, inf)",
            ));
        }
        if self.guard_interval == 0 {
            return Err(Error::invalid("dem.guard_interval", 0, ">= 1"));
        }
        if let TimeStep::Fixed(dt) = self.time_step {
            crate::error::require_positive("dem.time_step", dt)?;
        }
        self.contact_model.validate()?;
        Ok(())
    }
}
