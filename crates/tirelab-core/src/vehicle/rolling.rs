//! A rigid wheel that rolls without slipping, as stiff penalties: the
//! benchmark bicycle's knife-edge contact (Meijaard et al. 2007), which
//! the constraint's limit of large stiffness and creep damping reproduces
//! (docs/physics.md, the benchmark contact; the eigenvalues converge as
//! 1/stiffness and 1/creep, docs/validation.md).

use schemars::JsonSchema;
use serde::Deserialize;

use super::contact::{Contact, Vec3};

/// Normal force `stiffness * deflection + damping * rate` (never pulling),
/// and, while loaded, a tangential force `-creep * sliding` opposing the
/// sliding of the wheel's material point.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RigidRolling {
    /// N/m.
    pub stiffness: f64,
    /// N s/m.
    pub damping: f64,
    /// N s/m.
    pub creep: f64,
}

impl RigidRolling {
    /// The force of the road on the wheel at the contact point, world frame, N.
    pub fn force(&self, c: &Contact) -> Vec3 {
        if c.deflection <= 0.0 {
            return [0.0; 3];
        }
        let fz = (self.stiffness * c.deflection + self.damping * c.rate).max(0.0);
        if fz == 0.0 {
            return [0.0; 3];
        }
        let (fx, fy) = (-self.creep * c.sliding[0], -self.creep * c.sliding[1]);
        std::array::from_fn(|i| fz * c.z[i] + fx * c.x[i] + fy * c.y[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;
    use crate::vehicle::contact::{contact, Road, WheelPose};

    const KNIFE: Geometry = Geometry { unloaded_radius: 0.35, crown_radius: 0.0, tread_width: 0.0 };
    const LAW: RigidRolling = RigidRolling { stiffness: 1e6, damping: 1e3, creep: 1e4 };

    fn at(height: f64, velocity: Vec3, spin: f64) -> Contact {
        let w = WheelPose { centre: [0.0, 0.0, height], axis: [0.0, 1.0, 0.0], velocity, carrier_rate: [0.0; 3], spin };
        contact(&KNIFE, &w, &Road::default()).unwrap()
    }

    #[test]
    fn a_pressed_wheel_pushes_back_and_opposes_sliding() {
        let c = at(0.349, [10.0, 0.2, -0.01], 10.0 / 0.349);
        let f = LAW.force(&c);
        assert!((f[2] - (1e6 * 1e-3 + 1e3 * 0.01)).abs() < 1e-6, "{f:?}");
        assert!(f[0].abs() < 1e-6 && (f[1] + 1e4 * 0.2).abs() < 1e-9, "{f:?}");
    }

    #[test]
    fn a_wheel_in_the_air_or_leaving_fast_feels_nothing() {
        assert_eq!(LAW.force(&at(0.36, [10.0, 1.0, 0.0], 0.0)), [0.0; 3]);
        assert_eq!(LAW.force(&at(0.3499, [10.0, 1.0, 5.0], 0.0)), [0.0; 3]);
    }

    /// A locked wheel (no spin) dragged at V over the road while it sinks
    /// at w, turned by psi about the normal: its material point at the
    /// contact slides at the centre's velocity, so the road pushes it up by
    /// k d + c w and back against the sliding by creep V, whatever psi:
    /// F = (-creep V, 0, k d + c w) in the world frame (the contact frame's
    /// x, y turned by psi give it back). Round-off of the 1 mm deflection:
    /// 1e-6 N.
    #[test]
    fn a_locked_wheel_is_dragged_back_against_its_sliding() {
        let (v, sink) = (3.0, 0.02);
        for psi in [0.0f64, 0.4, -1.1, 2.5] {
            let w = WheelPose { centre: [0.0, 0.0, 0.349], axis: [-psi.sin(), psi.cos(), 0.0], velocity: [v, 0.0, -sink], carrier_rate: [0.0; 3], spin: 0.0 };
            let c = contact(&KNIFE, &w, &Road::default()).unwrap();
            let f = LAW.force(&c);
            let expected = [-1e4 * v, 0.0, 1e6 * 1e-3 + 1e3 * sink];
            assert!((0..3).all(|i| (f[i] - expected[i]).abs() < 1e-6), "psi {psi}: {f:?}");
        }
    }

    /// Just touching (no deflection) the wheel feels nothing even while it
    /// moves into the road: the law acts only on a pressed wheel.
    #[test]
    fn a_wheel_just_touching_feels_nothing() {
        let c = at(0.35, [10.0, 1.0, -2.0], 0.0);
        assert_eq!(c.deflection, 0.0);
        assert!(c.rate > 0.0);
        assert_eq!(LAW.force(&c), [0.0; 3]);
    }
}
