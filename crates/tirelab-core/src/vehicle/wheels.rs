//! Both wheels of a bike, one call per step: read their poses from the
//! multibody state, find each contact, and apply the road's force on each
//! wheel at its contact point.

use schemars::JsonSchema;
use serde::Deserialize;

use super::contact::{contact, Contact, Road};
use super::multibody::{apply_force, BodyStates, WheelLink};
use super::rolling::RigidRolling;
use crate::geometry::Geometry;
use crate::ConfigError;

/// A wheel as the Python package describes it: its body and spin degree of
/// freedom in the MuJoCo model, and its tire's section (a knife edge has a
/// crown radius of 0).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WheelConfig {
    pub body: usize,
    pub spin_dof: usize,
    pub unloaded_radius: f64,
    pub crown_radius: f64,
}

/// Both wheels and their contact law.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WheelsConfig {
    pub front: WheelConfig,
    pub rear: WheelConfig,
    pub rigid_rolling: RigidRolling,
}

impl WheelConfig {
    pub fn wheel(&self, key: &str) -> Result<Wheel, ConfigError> {
        let r = self.unloaded_radius;
        if !(r.is_finite() && r > 0.0) {
            return Err(ConfigError::new(&format!("{key}.unloaded_radius"), "must be finite and positive"));
        }
        if !(self.crown_radius >= 0.0 && self.crown_radius < r) {
            return Err(ConfigError::new(&format!("{key}.crown_radius"), "must be at least 0 and below unloaded_radius"));
        }
        let geometry = Geometry { unloaded_radius: r, crown_radius: self.crown_radius, tread_width: 0.0 };
        Ok(Wheel { link: WheelLink { body: self.body, spin_dof: self.spin_dof }, geometry })
    }
}

/// A wheel of the model: where it is, and the shape of its tire.
#[derive(Debug, Clone)]
pub struct Wheel {
    pub link: WheelLink,
    pub geometry: Geometry,
}

/// The front and rear wheels on a flat road, with the rigid rolling contact.
#[derive(Debug, Clone)]
pub struct Wheels {
    pub front: Wheel,
    pub rear: Wheel,
    pub road: Road,
    pub law: RigidRolling,
}

impl Wheels {
    pub fn new(cfg: &WheelsConfig) -> Result<Self, ConfigError> {
        let law = cfg.rigid_rolling;
        for (key, v) in [("stiffness", law.stiffness), ("damping", law.damping), ("creep", law.creep)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ConfigError::new(&format!("wheels.rigid_rolling.{key}"), "must be finite and not negative"));
            }
        }
        Ok(Self { front: cfg.front.wheel("wheels.front")?, rear: cfg.rear.wheel("wheels.rear")?, road: Road::default(), law })
    }

    /// The largest body index and degree of freedom the wheels read.
    pub fn extent(&self) -> (usize, usize) {
        let (f, r) = (self.front.link, self.rear.link);
        (f.body.max(r.body), f.spin_dof.max(r.spin_dof))
    }

    /// Adds the road's force on each wheel to `xfrc_applied` (zeroing the
    /// wheels' rows first) and returns the contacts (None: the wheel lies
    /// flat, no contact is defined and no force acts).
    pub fn apply(&self, states: &BodyStates, xfrc_applied: &mut [f64]) -> [Option<Contact>; 2] {
        [&self.front, &self.rear].map(|wheel| {
            let body = wheel.link.body;
            xfrc_applied[6 * body..6 * body + 6].fill(0.0);
            let c = contact(&wheel.geometry, &states.wheel(wheel.link), &self.road)?;
            apply_force(xfrc_applied, states, body, self.law.force(&c), c.point);
            Some(c)
        })
    }
}
