//! The multibody model's state as MuJoCo lays it out in `mjData`, read into
//! wheel poses, and the wheels' forces written back as applied wrenches.
//!
//! Arrays are row-major, one row per body: `xpos` (3) the body frame's
//! origin, `xmat` (9) its rotation (the columns are the body's axes),
//! `xipos` (3) its centre of mass, `cvel` (6) its velocity `[omega; v]` with
//! `v` the velocity of the body's point at `subtree_com[root]` (MuJoCo's
//! com-based velocity); `qvel` by degree of freedom; `xfrc_applied` (6) the
//! force and torque applied at the centre of mass. All in the world frame
//! (z up), SI.

use super::contact::{Vec3, WheelPose};

/// The state arrays of one `mjData`, borrowed.
pub struct BodyStates<'a> {
    pub xpos: &'a [f64],
    pub xmat: &'a [f64],
    pub xipos: &'a [f64],
    pub cvel: &'a [f64],
    /// The centre of mass of the root body's subtree (the point `cvel`'s
    /// linear parts refer to; the bike is one tree).
    pub root_com: Vec3,
    pub qvel: &'a [f64],
}

/// Where a wheel is in the model: its body and the degree of freedom of its
/// spin hinge (about the body's y axis, the wheel's left).
#[derive(Debug, Clone, Copy)]
pub struct WheelLink {
    pub body: usize,
    pub spin_dof: usize,
}

fn row3(a: &[f64], i: usize) -> Vec3 {
    [a[3 * i], a[3 * i + 1], a[3 * i + 2]]
}

impl BodyStates<'_> {
    /// Angular velocity of a body, rad/s.
    pub fn angular_velocity(&self, body: usize) -> Vec3 {
        [self.cvel[6 * body], self.cvel[6 * body + 1], self.cvel[6 * body + 2]]
    }

    /// Velocity of the body's material point at `p`, m/s.
    pub fn point_velocity(&self, body: usize, p: Vec3) -> Vec3 {
        let w = self.angular_velocity(body);
        let v = [self.cvel[6 * body + 3], self.cvel[6 * body + 4], self.cvel[6 * body + 5]];
        let r = [p[0] - self.root_com[0], p[1] - self.root_com[1], p[2] - self.root_com[2]];
        [v[0] + w[1] * r[2] - w[2] * r[1], v[1] + w[2] * r[0] - w[0] * r[2], v[2] + w[0] * r[1] - w[1] * r[0]]
    }

    /// The pose of a wheel: its body's origin is the wheel centre.
    pub fn wheel(&self, link: WheelLink) -> WheelPose {
        let b = link.body;
        let m = &self.xmat[9 * b..9 * b + 9];
        let axis = [m[1], m[4], m[7]];
        let centre = row3(self.xpos, b);
        let spin = self.qvel[link.spin_dof];
        let w = self.angular_velocity(b);
        WheelPose {
            centre,
            axis,
            velocity: self.point_velocity(b, centre),
            carrier_rate: [w[0] - spin * axis[0], w[1] - spin * axis[1], w[2] - spin * axis[2]],
            spin,
        }
    }

    pub fn centre_of_mass(&self, body: usize) -> Vec3 {
        row3(self.xipos, body)
    }
}

/// A force and torque on a body, at its centre of mass (what
/// `xfrc_applied` holds), world frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Wrench {
    pub body: usize,
    pub force: Vec3,
    pub torque: Vec3,
}

impl Wrench {
    /// A force applied at `point` on `body`: the force and its moment about the centre of mass.
    pub fn at_point(states: &BodyStates, body: usize, force: Vec3, point: Vec3) -> Self {
        let c = states.centre_of_mass(body);
        let r = [point[0] - c[0], point[1] - c[1], point[2] - c[2]];
        let torque = [r[1] * force[2] - r[2] * force[1], r[2] * force[0] - r[0] * force[2], r[0] * force[1] - r[1] * force[0]];
        Self { body, force, torque }
    }

    /// The same with a couple `moment` added, N m.
    pub fn with_couple(self, moment: Vec3) -> Self {
        Self { torque: std::array::from_fn(|i| self.torque[i] + moment[i]), ..self }
    }

    pub fn add_to(&self, xfrc_applied: &mut [f64]) {
        let row = &mut xfrc_applied[6 * self.body..6 * self.body + 6];
        for i in 0..3 {
            row[i] += self.force[i];
            row[3 + i] += self.torque[i];
        }
    }

    /// Its power on the body at the state, W.
    pub fn power(&self, states: &BodyStates) -> f64 {
        let v = states.point_velocity(self.body, states.centre_of_mass(self.body));
        let w = states.angular_velocity(self.body);
        (0..3).map(|i| self.force[i] * v[i] + self.torque[i] * w[i]).sum()
    }
}

/// Adds a force applied at `point` on `body` to `xfrc_applied`, as the
/// force and its moment about the body's centre of mass.
pub fn apply_force(xfrc_applied: &mut [f64], states: &BodyStates, body: usize, force: Vec3, point: Vec3) {
    Wrench::at_point(states, body, force, point).add_to(xfrc_applied);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One body spinning about z at w through the root's centre: its points
    /// move at w x r; the wheel's carrier rate is its rate less the spin.
    #[test]
    fn velocities_and_the_wheel_pose_follow_mujoco_layout() {
        // Body 1 at (1, 0, 0.3), its y axis the world's -x (turned +90 deg about z).
        let xpos = [0.0, 0.0, 0.0, 1.0, 0.0, 0.3];
        let xmat = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let cvel = [0.0; 6].into_iter().chain([0.5, -2.0, 0.7, 3.0, 0.0, 0.0]).collect::<Vec<_>>();
        let s = BodyStates { xpos: &xpos, xmat: &xmat, xipos: &xpos, cvel: &cvel, root_com: [0.0, 0.0, 0.3], qvel: &[0.0, 0.4] };
        let w = s.wheel(WheelLink { body: 1, spin_dof: 1 });
        assert_eq!(w.axis, [-1.0, 0.0, 0.0]);
        // v + w x (1, 0, 0): (3, 0.7, 2).
        assert_eq!(w.velocity, [3.0, 0.7, 2.0]);
        assert_eq!(w.carrier_rate, [0.5 + 0.4, -2.0, 0.7]);
        assert_eq!(w.spin, 0.4);
    }

    /// A force at a point adds the force and its moment about the centre of mass.
    #[test]
    fn a_force_at_a_point_is_a_force_and_a_moment_at_the_centre_of_mass() {
        let xipos = [0.0, 0.0, 0.0, 1.0, 2.0, 0.5];
        let s = BodyStates { xpos: &xipos, xmat: &[0.0; 18], xipos: &xipos, cvel: &[0.0; 12], root_com: [0.0; 3], qvel: &[] };
        let mut xfrc = [0.0; 12];
        apply_force(&mut xfrc, &s, 1, [0.0, 0.0, 100.0], [1.0, 2.3, 0.0]);
        apply_force(&mut xfrc, &s, 1, [10.0, 0.0, 0.0], [1.0, 2.0, 0.0]);
        // (0, 0.3, -0.5) x (0, 0, 100) + (0, 0, -0.5) x (10, 0, 0)
        let expected = [10.0, 0.0, 100.0, 30.0, -5.0, 0.0];
        assert!((0..6).all(|i| (xfrc[6 + i] - expected[i]).abs() < 1e-12), "{xfrc:?}");
        assert_eq!(&xfrc[..6], &[0.0; 6]);
    }

    /// Body 2 of three, every component non-zero, by hand: angular velocity
    /// w = (1, 2, 3), linear velocity (0.5, -0.25, 2) at the root's centre
    /// of mass (0.1, 0.2, 0.3); a point r = (4, 5, 6) from it moves at
    /// v + w x r, w x r = (2 6 - 3 5, 3 4 - 1 6, 1 5 - 2 4) = (-3, 6, -3).
    /// The wheel's axis is the body's y column (0.48, 0.64, 0.6) of its
    /// rotation, its carrier rate w less spin 2 times that axis. A force
    /// F = (1, 2, 3) at r = (4, 5, 6) from the centre of mass has the moment
    /// r x F = (5 3 - 6 2, 6 1 - 4 3, 4 2 - 5 1) = (3, -6, 3); with a couple
    /// (1, 0, 0) its power is F.v(com) + M.w = 6 + 1 = 7 W.
    #[test]
    fn rates_moments_and_power_of_a_body_in_general_position() {
        let mut cvel = vec![9.0; 12];
        cvel.extend([1.0, 2.0, 3.0, 0.5, -0.25, 2.0]);
        let mut xpos = vec![-7.0; 6];
        xpos.extend([4.1, 5.2, 6.3]);
        let mut xipos = vec![-8.0; 6];
        xipos.extend([4.1, 5.2, 6.3]);
        let mut xmat = vec![0.5; 18];
        // Columns x = (0.8, -0.6, 0), y = (0.48, 0.64, 0.6), z = x cross y = (-0.36, -0.48, 0.8).
        xmat.extend([0.8, 0.48, -0.36, -0.6, 0.64, -0.48, 0.0, 0.6, 0.8]);
        let qvel = [5.0, 5.0, 2.0, 5.0];
        let s = BodyStates { xpos: &xpos, xmat: &xmat, xipos: &xipos, cvel: &cvel, root_com: [0.1, 0.2, 0.3], qvel: &qvel };
        let close = |a: Vec3, b: Vec3| (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12);
        assert_eq!(s.angular_velocity(2), [1.0, 2.0, 3.0]);
        assert!(close(s.point_velocity(2, [4.1, 5.2, 6.3]), [0.5 - 3.0, -0.25 + 6.0, 2.0 - 3.0]), "{:?}", s.point_velocity(2, [4.1, 5.2, 6.3]));
        assert!(close(s.point_velocity(2, [0.1, 0.2, 0.3]), [0.5, -0.25, 2.0]));
        let w = s.wheel(WheelLink { body: 2, spin_dof: 2 });
        assert_eq!(w.centre, [4.1, 5.2, 6.3]);
        assert_eq!(w.axis, [0.48, 0.64, 0.6]);
        assert_eq!(w.spin, 2.0);
        assert!(close(w.velocity, [-2.5, 5.75, -1.0]), "{:?}", w.velocity);
        assert!(close(w.carrier_rate, [1.0 - 0.96, 2.0 - 1.28, 3.0 - 1.2]), "{:?}", w.carrier_rate);
        assert_eq!(s.centre_of_mass(2), [4.1, 5.2, 6.3]);
        let wrench = Wrench::at_point(&s, 2, [1.0, 2.0, 3.0], [8.1, 10.2, 12.3]);
        assert_eq!(wrench.body, 2);
        assert!(close(wrench.torque, [3.0, -6.0, 3.0]), "{:?}", wrench.torque);
        let wrench = wrench.with_couple([1.0, 0.0, 0.0]);
        assert!(close(wrench.torque, [4.0, -6.0, 3.0]) && wrench.force == [1.0, 2.0, 3.0], "{wrench:?}");
        assert!((wrench.power(&s) - 7.0).abs() < 1e-12, "{}", wrench.power(&s));
        let mut xfrc = [1.0; 18];
        wrench.add_to(&mut xfrc);
        assert_eq!(&xfrc[..12], &[1.0; 12]);
        assert!((0..6).all(|i| (xfrc[12 + i] - 1.0 - [1.0, 2.0, 3.0, 4.0, -6.0, 3.0][i]).abs() < 1e-12), "{xfrc:?}");
    }
}
