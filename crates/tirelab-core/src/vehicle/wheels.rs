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

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> WheelsConfig {
        WheelsConfig {
            front: WheelConfig { body: 3, spin_dof: 4, unloaded_radius: 0.35, crown_radius: 0.0 },
            rear: WheelConfig { body: 1, spin_dof: 9, unloaded_radius: 0.32, crown_radius: 0.08 },
            rigid_rolling: RigidRolling { stiffness: 1e6, damping: 1e3, creep: 1e4 },
        }
    }

    /// Radii and the law's coefficients are checked, each under its key; a
    /// knife edge (crown 0) and a crown just below the radius are wheels,
    /// with their body, spin dof and section; the wheels read up to the
    /// largest body and dof of either.
    #[test]
    fn wheels_are_checked_and_keep_their_links_and_sections() {
        let w = Wheels::new(&config()).unwrap();
        assert_eq!((w.front.link.body, w.front.link.spin_dof, w.rear.link.body, w.rear.link.spin_dof), (3, 4, 1, 9));
        assert_eq!((w.front.geometry.unloaded_radius, w.front.geometry.crown_radius), (0.35, 0.0));
        assert_eq!((w.rear.geometry.unloaded_radius, w.rear.geometry.crown_radius, w.rear.geometry.tread_width), (0.32, 0.08, 0.0));
        assert_eq!(w.extent(), (3, 9));
        let swapped = WheelsConfig { front: config().rear, rear: config().front, ..config() };
        assert_eq!(Wheels::new(&swapped).unwrap().extent(), (3, 9));
        type Edit = fn(&mut WheelsConfig);
        let refused: [(&str, Edit); 11] = [
            ("wheels.front.unloaded_radius", |c| c.front.unloaded_radius = 0.0),
            ("wheels.front.unloaded_radius", |c| c.front.unloaded_radius = -0.3),
            ("wheels.rear.unloaded_radius", |c| c.rear.unloaded_radius = f64::INFINITY),
            ("wheels.rear.unloaded_radius", |c| c.rear.unloaded_radius = f64::NAN),
            ("wheels.front.crown_radius", |c| c.front.crown_radius = -0.01),
            ("wheels.rear.crown_radius", |c| c.rear.crown_radius = 0.32),
            ("wheels.rear.crown_radius", |c| c.rear.crown_radius = f64::NAN),
            ("wheels.rigid_rolling.stiffness", |c| c.rigid_rolling.stiffness = -1.0),
            ("wheels.rigid_rolling.damping", |c| c.rigid_rolling.damping = f64::NAN),
            ("wheels.rigid_rolling.creep", |c| c.rigid_rolling.creep = f64::INFINITY),
            ("wheels.rigid_rolling.creep", |c| c.rigid_rolling.creep = -1e-9),
        ];
        for (key, edit) in refused {
            let mut c = config();
            edit(&mut c);
            assert_eq!(Wheels::new(&c).err().map(|e| e.key), Some(key.to_string()), "{key}");
        }
        let accepted: [Edit; 3] = [
            |c| c.rear.crown_radius = 0.32 * (1.0 - 1e-12),
            |c| c.rear.crown_radius = 0.0,
            |c| c.rigid_rolling = RigidRolling { stiffness: 0.0, damping: 0.0, creep: 0.0 },
        ];
        for edit in accepted {
            let mut c = config();
            edit(&mut c);
            assert!(Wheels::new(&c).is_ok());
        }
    }

    /// Front wheel (body 3, a knife edge of 0.35 m) 1 mm into the road,
    /// moving at (10, 0.2, -0.01) m/s and rolling at 10 / 0.349 rad/s about
    /// its axis, the world's y; rear wheel (body 1) 40 mm above it. By hand:
    /// the contact is (1.2, 0, 0) under the centre, the wheel's point there
    /// slides only sideways at 0.2 m/s, so the road pushes (0, -1e4 0.2,
    /// 1e6 1e-3 + 1e3 0.01) N there, and about the front's centre of mass,
    /// 5 mm behind its centre, r = (0.005, 0, -0.349) gives the moment
    /// r x F. The wheels' rows are cleared first, the other bodies' rows
    /// kept; a wheel lying flat has no contact and no force.
    #[test]
    fn the_road_pushes_each_wheel_at_its_contact() {
        let wheels = Wheels::new(&config()).unwrap();
        let spin = 10.0 / 0.349;
        // Bodies 0 to 3; the front at (1.2, 0, 0.349), the rear at (0, 0, 0.36).
        let xpos = [0.0, 0.0, 0.0, 0.0, 0.0, 0.36, 0.5, 0.0, 0.5, 1.2, 0.0, 0.349];
        let eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let xmat: Vec<f64> = (0..4).flat_map(|_| eye).collect();
        let mut xipos = xpos;
        xipos[9] -= 0.005;
        // cvel's linear part is the velocity at the root's centre of mass, put at the front's centre.
        let mut cvel = [0.0; 24];
        cvel[18..24].copy_from_slice(&[0.0, spin, 0.0, 10.0, 0.2, -0.01]);
        let mut qvel = [0.0; 10];
        qvel[4] = spin;
        let states = BodyStates { xpos: &xpos, xmat: &xmat, xipos: &xipos, cvel: &cvel, root_com: [1.2, 0.0, 0.349], qvel: &qvel };
        let mut xfrc = [7.0; 24];
        let [front, rear] = wheels.apply(&states, &mut xfrc);
        let front = front.unwrap();
        assert!((0..3).all(|i| (front.point[i] - [1.2, 0.0, 0.0][i]).abs() < 1e-12), "{front:?}");
        assert!(rear.unwrap().deflection < 0.0);
        let f = [0.0, -1e4 * 0.2, 1e6 * 0.001 + 1e3 * 0.01];
        let r = [0.005, 0.0, -0.349];
        let m = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
        let expected = [f[0], f[1], f[2], m[0], m[1], m[2]];
        assert!((0..6).all(|i| (xfrc[18 + i] - expected[i]).abs() < 1e-6), "{:?} vs {expected:?}", &xfrc[18..]);
        assert_eq!(&xfrc[6..12], &[0.0; 6]);
        assert_eq!(&xfrc[..6], &[7.0; 6]);
        assert_eq!(&xfrc[12..18], &[7.0; 6]);
        // The front lying flat (its axis the road's normal): no contact, its row cleared.
        let mut flat = xmat.clone();
        flat[27..36].copy_from_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0]);
        let states = BodyStates { xmat: &flat, ..states };
        let mut xfrc = [7.0; 24];
        let [front, _] = wheels.apply(&states, &mut xfrc);
        assert!(front.is_none());
        assert_eq!(&xfrc[18..24], &[0.0; 6]);
    }
}
