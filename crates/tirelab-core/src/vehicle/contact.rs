//! Contact of a motorcycle tire with a flat road, from the wheel's state.
//!
//! The tire's crown is a torus: circles of the crown radius `rho` swept
//! around the axle at `R0 - rho` (`R0` the unloaded radius, `Geometry`). On a
//! flat road of normal `n` the lowest point of the torus is below the centre
//! of the crown circle that is nearest the road: with the wheel's axis `a`
//! (unit, the wheel's left), the radial direction towards the road in the
//! wheel plane is `e = -(n - (n.a) a)/|n - (n.a) a|`, the crown centre
//! `C = c + (R0 - rho) e` and the contact point `P = C - rho n` (the crown
//! circle touches the road below its centre). So, with camber, the contact
//! moves across the crown: it lies `rho sin(gamma)` from the wheel plane, on
//! the shoulder towards which the wheel leans, at the arc length `-rho gamma`
//! on the developed tread (docs/conventions.md: positive camber, top to the
//! right, puts the patch on the right shoulder, y < 0).
//!
//! The contact frame (ISO-W, docs/conventions.md): `x` along the road in the
//! wheel plane (`a x n`, normalized), `y = n x x`, `z = n`. Camber is the
//! angle of the wheel plane to the road normal, `sin(gamma) = a.n`. The slip
//! velocities are those of the contact point on the road as a point of the wheel
//! carrier (the wheel without its spin): `v_P = v_c + W x (P - c)`, `vx =
//! v_P.x`, `vy = v_P.y`, `tan(alpha) = vy / |vx|`; the slip ratio is
//! `(omega Re - vx) / |vx|` with the spin `omega` relative to the carrier and
//! the effective rolling radius `Re` of the tire. The normal deflection `-(P -
//! road).n` (positive pressed into the road, negative in the air) gives the
//! load through the tire's radial stiffness; its rate is `-v_P.n` (the
//! lowest point of a surface of revolution moves as the carrier point under
//! it). The wheel's own material point at the contact moves at `v_P + omega
//! a x (P - c)`: its x and y parts are the sliding velocity of a rigid wheel
//! (zero when it rolls without slipping).

use crate::geometry::Geometry;

pub type Vec3 = [f64; 3];

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scaled(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn unit(a: Vec3) -> Option<Vec3> {
    let n = dot(a, a).sqrt();
    (n > 1e-12).then(|| scaled(a, 1.0 / n))
}

/// The state of a wheel in the world frame (z up), SI.
#[derive(Debug, Clone, Copy)]
pub struct WheelPose {
    /// Wheel centre, m.
    pub centre: Vec3,
    /// Spin axis, unit, pointing to the wheel's left.
    pub axis: Vec3,
    /// Velocity of the wheel centre, m/s.
    pub velocity: Vec3,
    /// Angular velocity of the wheel carrier (fork or swingarm), rad/s.
    pub carrier_rate: Vec3,
    /// Spin rate of the wheel about `axis` relative to its carrier, rad/s
    /// (positive rolling forward).
    pub spin: f64,
}

/// A flat road: its height and (unit) normal.
#[derive(Debug, Clone, Copy)]
pub struct Road {
    pub height: f64,
    pub normal: Vec3,
}

impl Default for Road {
    fn default() -> Self {
        Self { height: 0.0, normal: [0.0, 0.0, 1.0] }
    }
}

/// Where and how the tire touches the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point on the road (the lowest point of the crown), m.
    pub point: Vec3,
    /// Contact frame: x forward along the road in the wheel plane, y to the left, z the road normal.
    pub x: Vec3,
    pub y: Vec3,
    pub z: Vec3,
    /// Normal deflection of the crown into the road, m (negative: in the air, by that gap).
    pub deflection: f64,
    /// Inclination angle, rad (positive: wheel top to the right).
    pub camber: f64,
    /// Arc length of the contact across the developed crown from its centre line, m (positive left).
    pub tread_offset: f64,
    /// Velocity of the contact point of the carrier along x and y, m/s.
    pub vx: f64,
    pub vy: f64,
    /// Spin relative to the carrier, rad/s.
    pub spin: f64,
    /// Rate of the deflection, m/s.
    pub rate: f64,
    /// Velocity of the wheel's material point at the contact along x and y, m/s.
    pub sliding: [f64; 2],
    /// Unit vector in the wheel plane from the axle towards the road (`e`).
    pub radial: Vec3,
}

/// The speed below which the slip ratio's denominator is held (a standing
/// wheel has no slip ratio), m/s.
pub const SLIP_SPEED_FLOOR: f64 = 0.5;

impl Contact {
    /// How much shorter than upright the crown's rolling radius is at this
    /// camber: the contact lies at `R0 - rho + rho cos(gamma)` from the axle
    /// in the wheel plane, m.
    pub fn camber_radius_drop(&self, crown_radius: f64) -> f64 {
        crown_radius * (1.0 - self.camber.cos())
    }

    /// Slip angle, rad: `atan(vy / |vx|)`, so +-pi/2 for a contact moving
    /// only sideways and 0 for one that does not move (atan2(+-0, 0) = +-0).
    pub fn slip_angle(&self) -> f64 {
        self.vy.atan2(self.vx.abs())
    }

    /// Slip ratio `(omega Re - vx) / |vx|` at the tire's effective rolling
    /// radius `re`, with |vx| held at SLIP_SPEED_FLOOR below it.
    pub fn slip_ratio(&self, re: f64) -> f64 {
        (self.spin * re - self.vx) / self.vx.abs().max(SLIP_SPEED_FLOOR)
    }
}

/// The contact of the tire `g` on the wheel `w` with the `road`; None when
/// the wheel plane is parallel to the road (the wheel lies on its side).
pub fn contact(g: &Geometry, w: &WheelPose, road: &Road) -> Option<Contact> {
    let n = road.normal;
    let a = w.axis;
    let e = unit(add(scaled(n, -1.0), scaled(a, dot(n, a))))?;
    let crown_centre = add(w.centre, scaled(e, g.unloaded_radius - g.crown_radius));
    let point = add(crown_centre, scaled(n, -g.crown_radius));
    let x = unit(cross(a, n))?;
    let y = cross(n, x);
    let camber = dot(a, n).clamp(-1.0, 1.0).asin();
    // The crown's lowest point is pressed into the road by the deflection; the
    // contact is where it meets the road.
    let deflection = road.height - dot(point, n);
    let on_road = add(point, scaled(n, deflection));
    let lever = add(on_road, scaled(w.centre, -1.0));
    let v_point = add(w.velocity, cross(w.carrier_rate, lever));
    let v_material = add(v_point, scaled(cross(a, lever), w.spin));
    Some(Contact {
        point: on_road,
        x,
        y,
        z: n,
        deflection,
        camber,
        tread_offset: -g.crown_radius * camber,
        vx: dot(v_point, x),
        vy: dot(v_point, y),
        spin: w.spin,
        rate: -dot(v_point, n),
        sliding: [dot(v_material, x), dot(v_material, y)],
        radial: e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: Geometry = Geometry { unloaded_radius: 0.3, crown_radius: 0.08, tread_width: 0.2 };

    fn pose(centre: Vec3, axis: Vec3) -> WheelPose {
        WheelPose { centre, axis, velocity: [0.0; 3], carrier_rate: [0.0; 3], spin: 0.0 }
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-14)
    }

    #[test]
    fn an_upright_wheel_touches_below_its_centre() {
        let c = contact(&G, &pose([1.0, 2.0, 0.297], [0.0, 1.0, 0.0]), &Road::default()).unwrap();
        assert!(close(c.point, [1.0, 2.0, 0.0]), "{:?}", c.point);
        assert!((c.deflection - 0.003).abs() < 1e-15);
        assert!(close(c.x, [1.0, 0.0, 0.0]) && close(c.y, [0.0, 1.0, 0.0]) && close(c.z, [0.0, 0.0, 1.0]));
        assert_eq!((c.camber, c.tread_offset), (0.0, 0.0));
    }

    /// The torus at camber gamma (top to the right): its centre stands at
    /// (R0 - rho) cos(gamma) + rho above the road when it just touches, the
    /// contact lies (R0 - rho) sin(gamma) to the hub's left and on the right
    /// shoulder of the tread, at arc length -rho gamma.
    #[test]
    fn camber_moves_the_contact_across_the_crown() {
        for gamma in [0.3f64, 0.6, -0.9] {
            let axis = [0.0, gamma.cos(), gamma.sin()];
            let h = (0.3 - 0.08) * gamma.cos() + 0.08;
            let c = contact(&G, &pose([0.0, 0.0, h - 0.002], axis), &Road::default()).unwrap();
            assert!((c.camber - gamma).abs() < 1e-14);
            assert!((c.deflection - 0.002).abs() < 1e-14, "{}", c.deflection);
            assert!(close(c.point, [0.0, (0.3 - 0.08) * gamma.sin(), 0.0]), "{:?}", c.point);
            assert!((c.tread_offset + 0.08 * gamma).abs() < 1e-15);
            // Relative to the wheel plane, on the side it leans to (the crown's
            // lowest point, pressed 2 mm along the normal into the road).
            let from_plane = dot(add(c.point, scaled([0.0, 0.0, h - 0.002], -1.0)), axis);
            assert!((from_plane + (0.08 - 0.002) * gamma.sin()).abs() < 1e-14);
        }
    }

    /// A wheel turned left by psi while its centre moves along x: the contact
    /// slides to its right, vy = -V sin(psi), alpha = -psi (Fy > 0: to the left).
    #[test]
    fn heading_gives_the_slip_angle() {
        let (v, psi) = (20.0, 0.05f64);
        let w = WheelPose { velocity: [v, 0.0, 0.0], ..pose([0.0, 0.0, 0.3], [-psi.sin(), psi.cos(), 0.0]) };
        let c = contact(&G, &w, &Road::default()).unwrap();
        assert!((c.vx - v * psi.cos()).abs() < 1e-13 && (c.vy + v * psi.sin()).abs() < 1e-13);
        assert!((c.slip_angle() + psi).abs() < 1e-14);
    }

    /// The carrier's roll rate p moves the contact point sideways at p h
    /// (h the height of the centre over it); the spin gives the slip ratio.
    #[test]
    fn carrier_rates_and_spin_give_the_contact_velocity_and_slip_ratio() {
        let w = WheelPose { velocity: [15.0, 0.0, 0.0], carrier_rate: [0.4, 0.0, 0.0], spin: 52.0, ..pose([0.0, 0.0, 0.29], [0.0, 1.0, 0.0]) };
        let c = contact(&G, &w, &Road::default()).unwrap();
        assert!((c.vy - 0.4 * 0.29).abs() < 1e-14);
        assert!((c.slip_ratio(0.295) - (52.0 * 0.295 - 15.0) / 15.0).abs() < 1e-14);
        let standing = Contact { vx: 0.0, vy: 0.0, ..c };
        assert!(standing.slip_ratio(0.3).is_finite() && standing.slip_angle() == 0.0);
    }

    /// A wheel of loaded radius r rolling at spin V / r does not slide; its
    /// centre sinking at w raises the deflection at w.
    #[test]
    fn a_rolling_wheel_does_not_slide_and_sinking_raises_the_deflection() {
        let (v, r) = (12.0, 0.297);
        let w = WheelPose { velocity: [v, 0.5, -0.2], carrier_rate: [0.0, 0.0, 0.0], spin: v / r, ..pose([0.0, 0.0, r], [0.0, 1.0, 0.0]) };
        let c = contact(&G, &w, &Road::default()).unwrap();
        assert!(c.sliding[0].abs() < 1e-13 && (c.sliding[1] - 0.5).abs() < 1e-15, "{:?}", c.sliding);
        assert!((c.rate - 0.2).abs() < 1e-15);
        // A roll rate p about the centre moves the contact (r below) sideways at p r.
        let rolling = WheelPose { carrier_rate: [0.3, 0.0, 0.0], ..w };
        let c = contact(&G, &rolling, &Road::default()).unwrap();
        assert!((c.sliding[1] - (0.5 + 0.3 * r)).abs() < 1e-14);
    }

    #[test]
    fn a_wheel_in_the_air_has_a_negative_deflection() {
        let c = contact(&G, &pose([0.0, 0.0, 0.35], [0.0, 1.0, 0.0]), &Road::default()).unwrap();
        assert!((c.deflection + 0.05).abs() < 1e-15);
        assert!(contact(&G, &pose([0.0, 0.0, 0.35], [0.0, 0.0, 1.0]), &Road::default()).is_none());
    }

    /// Turning the whole scene about the road normal, or raising the road
    /// with the wheel, changes none of the contact's scalars.
    #[test]
    fn the_contact_does_not_depend_on_where_the_scene_is() {
        let w = WheelPose { centre: [0.3, -0.2, 0.25], axis: [0.1, 0.9, 0.3], velocity: [12.0, 1.5, -0.3], carrier_rate: [0.2, -0.1, 0.5], spin: 40.0 };
        let w = WheelPose { axis: unit(w.axis).unwrap(), ..w };
        let base = contact(&G, &w, &Road::default()).unwrap();
        let turn = |v: Vec3, t: f64| [v[0] * t.cos() - v[1] * t.sin(), v[0] * t.sin() + v[1] * t.cos(), v[2]];
        for t in [0.7, 2.5, -1.9] {
            let moved = WheelPose {
                centre: add(turn(w.centre, t), [0.0, 0.0, 1.5]),
                axis: turn(w.axis, t),
                velocity: turn(w.velocity, t),
                carrier_rate: turn(w.carrier_rate, t),
                spin: w.spin,
            };
            let c = contact(&G, &moved, &Road { height: 1.5, normal: [0.0, 0.0, 1.0] }).unwrap();
            let scalars = |c: &Contact| [c.deflection, c.camber, c.vx, c.vy, c.tread_offset, c.rate, c.sliding[0], c.sliding[1]];
            for (a, b) in scalars(&c).into_iter().zip(scalars(&base)) {
                assert!((a - b).abs() < 1e-12, "{a} vs {b}");
            }
        }
    }

    /// A contact that moves only sideways slips at a right angle:
    /// alpha = atan2(vy, 0) = +-pi/2 (only a contact that does not move at
    /// all has alpha 0).
    #[test]
    fn a_contact_moving_sideways_slips_at_a_right_angle() {
        let w = WheelPose { velocity: [0.0, 2.0, 0.0], ..pose([0.0, 0.0, 0.3], [0.0, 1.0, 0.0]) };
        let c = contact(&G, &w, &Road::default()).unwrap();
        assert_eq!((c.vx, c.vy), (0.0, 2.0));
        assert_eq!(c.slip_angle(), std::f64::consts::FRAC_PI_2);
        assert_eq!(Contact { vy: -2.0, ..c }.slip_angle(), -std::f64::consts::FRAC_PI_2);
    }

    /// Just touching at camber gamma, the contact lies R0 - rho + rho
    /// cos(gamma) from the axle within the wheel plane (the crown circle's
    /// centre R0 - rho out, then rho along the normal, whose part in the
    /// plane is cos(gamma)): the drop from R0 is rho (1 - cos(gamma)).
    #[test]
    fn the_rolling_radius_drops_with_camber_as_the_contact_moves_round_the_crown() {
        for gamma in [0.0f64, 0.5, -0.9] {
            let axis = [0.0, gamma.cos(), gamma.sin()];
            let centre = [0.0, 0.0, (0.3 - 0.08) * gamma.cos() + 0.08];
            let c = contact(&G, &pose(centre, axis), &Road::default()).unwrap();
            let lever = add(c.point, scaled(centre, -1.0));
            let in_plane = add(lever, scaled(axis, -dot(lever, axis)));
            let radius = dot(in_plane, in_plane).sqrt();
            let drop = c.camber_radius_drop(0.08);
            assert!((radius - (0.3 - drop)).abs() < 1e-14, "gamma {gamma}: {radius} vs {}", 0.3 - drop);
            assert!((drop - 0.08 * (1.0 - gamma.cos())).abs() < 1e-15);
        }
    }
}
