//! The virtual rider: follows a path at a target speed.
//!
//! Path following by pure pursuit (Coulter 1992): the rider looks ahead by
//! `preview` seconds (at least `min_preview_distance`) to the path point at
//! that distance along the path from the nearest point, and asks for the
//! curvature of the circle through the rear contact tangent to the heading
//! that reaches it, `k = 2 y_L / L^2` (`y_L` the point's offset to the left,
//! `L` its distance). The lean that turns on that curvature in steady state,
//! `phi = -atan(v^2 k / g)` (positive roll leans right, a left turn leans
//! left), is the target of the roll loop, which steers by torque, the way
//! riders countersteer (a torque to the left, turning the front wheel left,
//! runs it out from under the bike and leans it right):
//! `tau = -k_roll (phi - phi_ref) - k_roll_rate p - k_steer_rate delta'`,
//! the gains data (`RiderGains`). The speed loop gives a wheel torque:
//! positive drives the rear wheel (to the drive's limit), negative brakes
//! both (the brakes' share and limit). Its target is the path's speed
//! `speed_preview` seconds ahead, so that the rider brakes before a corner;
//! the torque is what the bike needs for the path's mean acceleration from
//! here to there (which ramps the brakes on over `speed_preview`, as a rider
//! squeezes the lever) and its drag at the present speed (`SpeedFeedforward`: a rider knows how
//! hard the bike brakes and pulls), plus a PI on the speed error.
//! The rider's upper body leans into the turn, relative to the frame, by
//! `body_lean` times the target roll (at most `max_body_lean`): hanging off,
//! which moves the centre of mass inside so that the bike leans less.

use schemars::JsonSchema;
use serde::Deserialize;

use crate::ConfigError;

/// A path sampled at equal arc lengths `ds` from its start, with the target
/// speed at each point (m, m/s).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Path {
    pub ds: f64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub speed: Vec<f64>,
}

/// The rider's gains (SI).
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RiderGains {
    /// Preview time, s, and the shortest preview distance, m.
    pub preview: f64,
    pub min_preview_distance: f64,
    /// Steering torque per roll error, N m/rad; per roll rate, N m s/rad;
    /// per steer rate (the arms' damping), N m s/rad.
    pub roll: f64,
    pub roll_rate: f64,
    pub steer_rate: f64,
    /// Wheel torque per speed error, N m s/m, and per its integral, N m/m;
    /// the error is against the target speed this far ahead, s (a rider
    /// brakes before the corner, not in it).
    pub speed: f64,
    pub speed_integral: f64,
    pub speed_preview: f64,
    /// The largest lean the rider asks for, rad.
    pub max_lean: f64,
    /// The upper body's lean relative to the frame, per target roll (0: in
    /// line with the bike), and its largest, rad.
    pub body_lean: f64,
    pub max_body_lean: f64,
    /// How the rider's pace follows the tires' grip: the plan's speed times
    /// the lower grip factor of the two tires to this power (0: the plan
    /// whatever the grip; 1/2: the speed of a grip-limited bend, v^2 ~ mu,
    /// as a rider builds the pace while cold tires warm, or rides a wet road slower).
    pub grip_pace: f64,
}

/// What the rider knows of the bike: the wheel torque that accelerates it
/// by 1 m/s^2 (its mass and the wheels' spin inertia times the rear's
/// unloaded radius, N m s^2/m) and the one that holds its drag at 1 m/s
/// (half the air density times the drag area and that radius, N m s^2/m^2).
/// The rolling resistance (a few tens of newtons) is left to the PI.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpeedFeedforward {
    pub torque_per_acceleration: f64,
    pub torque_per_speed_squared: f64,
}

/// What the rider sees of the bike.
#[derive(Debug, Clone, Copy)]
pub struct Sensed {
    /// Rear contact reference point, m, and heading, rad.
    pub x: f64,
    pub y: f64,
    pub heading: f64,
    /// Forward speed, m/s; roll, rad; roll rate, rad/s; steer rate, rad/s.
    pub speed: f64,
    pub roll: f64,
    pub roll_rate: f64,
    pub steer_rate: f64,
    /// The lower of the two tires' grip factors (1: the grip the plan is for).
    pub grip: f64,
}

/// What the rider does.
#[derive(Debug, Clone, Copy, Default)]
pub struct Commands {
    /// Steering torque, N m (positive turns the handlebars left).
    pub steer_torque: f64,
    /// Wheel torque asked for, N m (positive drive, negative brake).
    pub wheel_torque: f64,
    /// The lean the rider aims at, rad, and the path's arc length at the nearest point, m.
    pub target_roll: f64,
    /// The upper body's lean relative to the frame the rider aims at, rad (positive to the right).
    pub target_body_lean: f64,
    pub station: f64,
    /// Distance to the left of the path, m.
    pub lateral_error: f64,
    pub target_speed: f64,
    /// The preview reaches the path's end: the maneuver is over.
    pub finished: bool,
}

pub struct Rider {
    path: Path,
    gains: RiderGains,
    feedforward: SpeedFeedforward,
    gravity: f64,
    nearest: usize,
    speed_error_integral: f64,
    /// The largest drive and brake torques (N m): the speed error is not
    /// integrated while the torque asked for is beyond them (no wind-up).
    torque_limits: (f64, f64),
}

impl Path {
    fn validate(&self) -> Result<(), ConfigError> {
        let n = self.x.len();
        if n < 2 || self.y.len() != n || self.speed.len() != n {
            return Err(ConfigError::new("rider.path", "needs x, y and speed of the same length, 2 points or more"));
        }
        if !(self.ds.is_finite() && self.ds > 0.0) {
            return Err(ConfigError::new("rider.path.ds", "must be finite and positive"));
        }
        if self.x.iter().chain(&self.y).chain(&self.speed).any(|v| !v.is_finite()) {
            return Err(ConfigError::new("rider.path", "has a non-finite value"));
        }
        Ok(())
    }

    fn len(&self) -> usize {
        self.x.len()
    }

    /// The point at arc length `s` (linear between samples, held at the ends).
    fn at(&self, s: f64) -> (f64, f64, f64) {
        let u = (s / self.ds).clamp(0.0, (self.len() - 1) as f64);
        let i = (u.floor() as usize).min(self.len() - 2);
        let f = u - i as f64;
        let lerp = |a: &[f64]| a[i] + f * (a[i + 1] - a[i]);
        (lerp(&self.x), lerp(&self.y), lerp(&self.speed))
    }

    /// The target's mean acceleration along the path from arc length `from`
    /// to `to`, m/s^2: the change of v^2/2 over the distance (over the
    /// samples either side of `from` when the two are closer than that).
    fn acceleration(&self, from: f64, to: f64) -> f64 {
        let (a, b) = if to - from >= 2.0 * self.ds { (from, to) } else { (from - self.ds, from + self.ds) };
        let v2 = |s: f64| self.at(s).2.powi(2);
        (v2(b) - v2(a)) / (2.0 * (b - a))
    }

    /// The arc length at the end, m.
    pub fn length(&self) -> f64 {
        self.ds * (self.len() - 1) as f64
    }
}

impl Rider {
    pub fn new(path: Path, gains: RiderGains, feedforward: SpeedFeedforward, gravity: f64, torque_limits: (f64, f64)) -> Result<Self, ConfigError> {
        path.validate()?;
        let f = [feedforward.torque_per_acceleration, feedforward.torque_per_speed_squared];
        if f.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(ConfigError::new("bike.speed_feedforward", "must be finite and not negative"));
        }
        let g = [gains.preview, gains.min_preview_distance, gains.roll, gains.roll_rate, gains.steer_rate, gains.speed, gains.speed_integral, gains.speed_preview, gains.max_lean, gains.body_lean, gains.max_body_lean, gains.grip_pace];
        if g.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(ConfigError::new("rider.gains", "must be finite and not negative"));
        }
        if gains.grip_pace > 1.0 {
            return Err(ConfigError::new("rider.gains.grip_pace", "must be between 0 and 1"));
        }
        Ok(Self { path, gains, feedforward, gravity, nearest: 0, speed_error_integral: 0.0, torque_limits })
    }

    /// The largest brake torque the bike now gives, N m (it moves with the
    /// brakes' split: the speed error is not integrated beyond it).
    pub fn set_brake_limit(&mut self, brake: f64) {
        self.torque_limits.1 = brake;
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The nearest path sample, searched from the last one forwards and
    /// backwards while the distance falls (the rider moves little per step).
    fn nearest(&mut self, x: f64, y: f64) -> usize {
        let p = &self.path;
        let d2 = |i: usize| (p.x[i] - x).powi(2) + (p.y[i] - y).powi(2);
        let mut i = self.nearest;
        while i + 1 < p.len() && d2(i + 1) <= d2(i) {
            i += 1;
        }
        while i > 0 && d2(i - 1) < d2(i) {
            i -= 1;
        }
        self.nearest = i;
        i
    }

    /// The rider's commands at the sensed state, over a step `dt`.
    pub fn command(&mut self, s: &Sensed, dt: f64) -> Commands {
        let g = self.gains;
        let i = self.nearest(s.x, s.y);
        let station = i as f64 * self.path.ds;
        let (hx, hy) = (s.heading.cos(), s.heading.sin());
        let (px, py) = (self.path.x[i], self.path.y[i]);
        let lateral_error = -hy * (s.x - px) + hx * (s.y - py);
        let reach = (g.preview * s.speed.abs()).max(g.min_preview_distance);
        let (ax, ay, _) = self.path.at(station + reach);
        let (dx, dy) = (ax - s.x, ay - s.y);
        let ahead_left = -hy * dx + hx * dy;
        let l2 = (dx * dx + dy * dy).max(1e-6);
        let curvature = 2.0 * ahead_left / l2;
        let target_roll = (-(s.speed * s.speed * curvature / self.gravity).atan()).clamp(-g.max_lean, g.max_lean);
        let target_body_lean = (g.body_lean * target_roll).clamp(-g.max_body_lean, g.max_body_lean);
        let steer_torque = -g.roll * (s.roll - target_roll) - g.roll_rate * s.roll_rate - g.steer_rate * s.steer_rate;
        let ahead = station + g.speed_preview * s.speed.abs();
        // The pace the grip allows: speeds times `pace`, so accelerations times its square.
        let pace = s.grip.max(0.0).powf(g.grip_pace);
        let target_speed = pace * self.path.at(ahead).2;
        let error = target_speed - s.speed;
        let integral = self.speed_error_integral + error * dt;
        let ff = self.feedforward;
        let needed = ff.torque_per_acceleration * pace * pace * self.path.acceleration(station, ahead) + ff.torque_per_speed_squared * s.speed * s.speed.abs();
        let wheel_torque = needed + g.speed * error + g.speed_integral * integral;
        let (drive, brake) = self.torque_limits;
        if !(wheel_torque > drive && error > 0.0 || wheel_torque < -brake && error < 0.0) {
            self.speed_error_integral = integral;
        }
        let finished = station + reach >= self.path.length();
        Commands { steer_torque, wheel_torque, target_roll, target_body_lean, station, lateral_error, target_speed, finished }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GAINS: RiderGains = RiderGains {
        preview: 1.0, min_preview_distance: 4.0, roll: 150.0, roll_rate: 30.0, steer_rate: 6.0, speed: 120.0,
        speed_integral: 30.0, speed_preview: 0.5, max_lean: 1.0, body_lean: 0.0, max_body_lean: 0.5, grip_pace: 0.0,
    };

    /// A straight along x braking at `a` m/s^2 from `v0` m/s (v^2 = v0^2 - 2 a s).
    fn braking_path(v0: f64, a: f64) -> Path {
        let ds = 0.5;
        let n = 401;
        let s = |i: usize| ds * i as f64;
        Path {
            ds,
            x: (0..n).map(s).collect(),
            y: vec![0.0; n],
            speed: (0..n).map(|i| (v0 * v0 - 2.0 * a * s(i)).max(1.0).sqrt()).collect(),
        }
    }

    #[test]
    fn on_the_target_speed_the_wheel_torque_is_what_the_bike_needs() {
        // On the path at its speed, no error: the torque is the mass's
        // m a R and the drag's c v^2, by hand.
        let (v0, a, m_r, c) = (40.0, 8.0, 235.0 * 0.31, 0.5 * 1.225 * 0.3 * 0.31);
        let ff = SpeedFeedforward { torque_per_acceleration: m_r, torque_per_speed_squared: c };
        // The speed loop's gains off: the feedforward alone.
        let gains = RiderGains { speed: 0.0, speed_integral: 0.0, ..GAINS };
        let mut rider = Rider::new(braking_path(v0, a), gains, ff, 9.81, (600.0, 1200.0)).unwrap();
        // At s = 50 m the target 0.5 s ahead is where the path's speed is, at the present speed v.
        let s = 50.0;
        let v_here = (v0 * v0 - 2.0 * a * s).sqrt();
        // The speed the bike has when the point 0.5 v ahead is at v: solve v = v(s + 0.5 v) by iteration.
        let mut v = v_here;
        for _ in 0..100 {
            v = (v0 * v0 - 2.0 * a * (s + 0.5 * v)).sqrt();
        }
        let sensed = Sensed { x: s, y: 0.0, heading: 0.0, speed: v, roll: 0.0, roll_rate: 0.0, steer_rate: 0.0, grip: 1.0 };
        let c_out = rider.command(&sensed, 1e-3);
        // The path's speed is linear between its 0.5 m samples: off v by at
        // most ds^2 |v''| / 8 = 1.3e-4 m/s here, and the mean acceleration
        // of v^2 / 2 from here to there by 6e-5 of itself.
        assert!((c_out.target_speed - v).abs() < 2e-4, "{} {v}", c_out.target_speed);
        // The path's mean acceleration from here to there is -a (v^2 linear in s).
        let expected = -m_r * a + c * v * v;
        assert!((c_out.wheel_torque - expected).abs() < 1e-4 * expected.abs(), "{} {expected}", c_out.wheel_torque);
    }

    #[test]
    fn the_pace_follows_the_grip_as_a_grip_limited_bend_does() {
        // At grip 0.81 and grip_pace 1/2: the plan's speed times 0.9 and its
        // acceleration times 0.81 (v^2 ~ mu); at grip_pace 0 the plan itself.
        let (v0, a, m_r) = (40.0, 8.0, 70.0);
        let ff = SpeedFeedforward { torque_per_acceleration: m_r, torque_per_speed_squared: 0.0 };
        let s = 50.0;
        let command = |pace: f64, grip: f64, speed: f64| {
            let gains = RiderGains { speed: 0.0, speed_integral: 0.0, grip_pace: pace, ..GAINS };
            let mut rider = Rider::new(braking_path(v0, a), gains, ff, 9.81, (600.0, 1200.0)).unwrap();
            rider.command(&Sensed { x: s, y: 0.0, heading: 0.0, speed, roll: 0.0, roll_rate: 0.0, steer_rate: 0.0, grip }, 1e-3)
        };
        let v = 30.0;
        let planned = command(0.0, 0.81, v);
        let paced = command(0.5, 0.81, v);
        assert!((paced.target_speed - 0.9 * planned.target_speed).abs() < 1e-12 * planned.target_speed);
        assert!((paced.wheel_torque - 0.81 * planned.wheel_torque).abs() < 1e-12 * planned.wheel_torque.abs());
        assert!((command(0.5, 1.0, v).target_speed - planned.target_speed).abs() < 1e-12 * planned.target_speed);
        // A grip_pace beyond 1 is refused.
        let gains = RiderGains { grip_pace: 1.5, ..GAINS };
        let e = Rider::new(braking_path(v0, a), gains, ff, 9.81, (600.0, 1200.0)).err().unwrap();
        assert!(e.to_string().contains("grip_pace"), "{e}");
    }

    #[test]
    fn a_negative_or_non_finite_feedforward_is_refused() {
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let ff = SpeedFeedforward { torque_per_acceleration: bad, torque_per_speed_squared: 0.0 };
            let e = Rider::new(braking_path(30.0, 5.0), GAINS, ff, 9.81, (600.0, 1200.0)).err().unwrap();
            assert!(e.to_string().contains("bike.speed_feedforward"), "{e}");
        }
    }

    /// A straight path along x at `v` m/s: 0.5 m samples, 200 m long.
    fn straight(v: f64) -> Path {
        let n = 401;
        Path { ds: 0.5, x: (0..n).map(|i| 0.5 * i as f64).collect(), y: vec![0.0; n], speed: vec![v; n] }
    }

    fn sensed(x: f64, y: f64, heading: f64, speed: f64) -> Sensed {
        Sensed { x, y, heading, speed, roll: 0.0, roll_rate: 0.0, steer_rate: 0.0, grip: 1.0 }
    }

    const NO_FEEDFORWARD: SpeedFeedforward = SpeedFeedforward { torque_per_acceleration: 0.0, torque_per_speed_squared: 0.0 };

    #[test]
    fn a_path_is_checked_under_its_keys() {
        let key = |p: Path| Rider::new(p, GAINS, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).err().map(|e| (e.key, e.message));
        assert_eq!(key(straight(20.0)), None);
        let two = Path { ds: 1.0, x: vec![0.0, 1.0], y: vec![0.0; 2], speed: vec![10.0; 2] };
        assert_eq!(key(two.clone()), None, "two points are a path");
        let lengths = |e: Option<(String, String)>| e.is_some_and(|(k, m)| k == "rider.path" && m.contains("same length"));
        assert!(lengths(key(Path { x: vec![0.0], y: vec![0.0], speed: vec![10.0], ..two.clone() })), "one point");
        assert!(lengths(key(Path { y: vec![0.0; 3], ..two.clone() })), "y longer than x");
        assert!(lengths(key(Path { speed: vec![10.0; 1], ..two.clone() })), "speed shorter than x");
        for ds in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(key(Path { ds, ..two.clone() }).map(|e| e.0), Some("rider.path.ds".to_string()), "ds {ds}");
        }
        let finite = |e: Option<(String, String)>| e.is_some_and(|(k, m)| k == "rider.path" && m.contains("non-finite"));
        assert!(finite(key(Path { x: vec![0.0, f64::NAN], ..two.clone() })));
        assert!(finite(key(Path { y: vec![f64::INFINITY, 0.0], ..two.clone() })));
        assert!(finite(key(Path { speed: vec![10.0, f64::NEG_INFINITY], ..two.clone() })));
    }

    #[test]
    fn every_gain_must_be_finite_and_not_negative() {
        let set = |i: usize, v: f64| {
            let mut g = GAINS;
            let slots = [
                &mut g.preview, &mut g.min_preview_distance, &mut g.roll, &mut g.roll_rate, &mut g.steer_rate, &mut g.speed,
                &mut g.speed_integral, &mut g.speed_preview, &mut g.max_lean, &mut g.body_lean, &mut g.max_body_lean, &mut g.grip_pace,
            ];
            *slots.into_iter().nth(i).unwrap() = v;
            g
        };
        for i in 0..12 {
            for bad in [-0.1, f64::NAN, f64::INFINITY] {
                let e = Rider::new(straight(20.0), set(i, bad), NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).err().expect("refused");
                assert_eq!(e.key, "rider.gains", "gain {i} = {bad}");
            }
            assert!(Rider::new(straight(20.0), set(i, 0.0), NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).is_ok(), "gain {i} = 0");
        }
        assert!(Rider::new(straight(20.0), set(11, 1.0), NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).is_ok(), "grip_pace 1");
        let ff = SpeedFeedforward { torque_per_acceleration: 0.0, torque_per_speed_squared: -1.0 };
        assert_eq!(Rider::new(straight(20.0), GAINS, ff, 9.81, (600.0, 1200.0)).err().unwrap().key, "bike.speed_feedforward");
    }

    #[test]
    fn the_path_is_read_between_its_samples_and_held_at_its_ends() {
        // x = s^2, y = 3 - s, speed = 10 + s at samples 0.5 m apart, 4 samples (1.5 m).
        let s: Vec<f64> = (0..4).map(|i| 0.5 * i as f64).collect();
        let p = Path { ds: 0.5, x: s.iter().map(|s| s * s).collect(), y: s.iter().map(|s| 3.0 - s).collect(), speed: s.iter().map(|s| 10.0 + s).collect() };
        assert_eq!(p.length(), 1.5);
        // At 0.6 m: 1/5 of the way from the sample at 0.5 to the one at 1.0.
        let (x, y, v) = p.at(0.6);
        assert!((x - (0.25 + 0.2 * 0.75)).abs() < 1e-15 && (y - 2.4).abs() < 1e-15 && (v - 10.6).abs() < 1e-15, "{x} {y} {v}");
        // In the last segment, at its end, and beyond either end.
        let (x, _, _) = p.at(1.4);
        assert!((x - (1.0 + 0.8 * 1.25)).abs() < 1e-14, "{x}");
        assert_eq!(p.at(1.5), (2.25, 1.5, 11.5));
        assert_eq!(p.at(7.0), (2.25, 1.5, 11.5));
        assert_eq!(p.at(-2.0), (0.0, 3.0, 10.0));
        // A longer path: the segment index is not capped early (x = s^2 at 1 m samples).
        let long = Path { ds: 1.0, x: (0..11).map(|i| (i * i) as f64).collect(), y: vec![0.0; 11], speed: vec![1.0; 11] };
        assert_eq!(long.at(8.5).0, 72.5);
    }

    #[test]
    fn the_target_s_acceleration_is_the_change_of_half_v_squared_over_the_distance() {
        // speed = s (v^2 / 2 = s^2 / 2): the mean acceleration from a to b is (a + b) / 2.
        let n = 41;
        let p = Path { ds: 0.5, x: (0..n).map(|i| 0.5 * i as f64).collect(), y: vec![0.0; n], speed: (0..n).map(|i| 0.5 * i as f64).collect() };
        // Over 4 m (more than two samples): from 3 to 7 m, 5 m/s^2, v^2 read at the samples.
        assert!((p.acceleration(3.0, 7.0) - 5.0).abs() < 1e-12);
        // Exactly two samples apart: the span itself, 3.5.
        assert!((p.acceleration(3.0, 4.0) - 3.5).abs() < 1e-12);
        // Closer than that: the samples either side of `from`, its own value 3.
        assert!((p.acceleration(3.0, 3.2) - 3.0).abs() < 1e-12);
        assert!((p.acceleration(3.0, 3.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_rider_steers_for_the_circle_through_the_point_ahead() {
        // The bike 0.3 m left of a straight path at x = 10.2, heading 0.1 rad
        // to its left, at 15 m/s: the preview (1 s, 15 m beyond the nearest
        // sample at 10 m) is the path's point (25, 0).
        let gains = RiderGains { roll: 150.0, roll_rate: 30.0, steer_rate: 6.0, body_lean: 0.4, max_body_lean: 0.5, max_lean: 1.0, ..GAINS };
        let mut rider = Rider::new(straight(20.0), gains, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        let (x, y, h, v) = (10.2, 0.3, 0.1_f64, 15.0);
        let s = Sensed { roll: 0.05, roll_rate: 0.2, steer_rate: -0.4, ..sensed(x, y, h, v) };
        let c = rider.command(&s, 1e-3);
        assert_eq!(c.station, 10.0);
        // The offset from the nearest sample (10, 0) to the bike's left.
        let left = [-h.sin(), h.cos()];
        assert!((c.lateral_error - (left[0] * 0.2 + left[1] * 0.3)).abs() < 1e-14, "{}", c.lateral_error);
        // The circle tangent to the heading at the bike with the curvature
        // asked for passes through (25, 0): its centre is 1/k to the left.
        let k = (-c.target_roll).tan() * 9.81 / (v * v);
        assert!(k < 0.0, "the point is to the right: a right turn, leaning right ({})", c.target_roll);
        let centre = [x + left[0] / k, y + left[1] / k];
        let r = ((25.0 - centre[0]).powi(2) + (0.0 - centre[1]).powi(2)).sqrt();
        assert!((r - 1.0 / k.abs()).abs() < 1e-9 / k.abs(), "{r} vs {}", 1.0 / k.abs());
        // The roll loop's torque, and the upper body hanging off by 0.4 of the lean.
        let tau = -150.0 * (0.05 - c.target_roll) - 30.0 * 0.2 - 6.0 * -0.4;
        assert!((c.steer_torque - tau).abs() < 1e-12, "{} {tau}", c.steer_torque);
        assert!((c.target_body_lean - 0.4 * c.target_roll).abs() < 1e-15);
        assert_eq!(c.target_speed, 20.0);
        assert!(!c.finished);
    }

    #[test]
    fn leans_are_capped_and_the_preview_has_a_shortest_distance() {
        // 2 m right of the path, heading along it, slow: the preview is the
        // shortest (4 m ahead of the nearest sample), the point (14, 0) at
        // 2 m left: k = 2 * 2 / 20.
        let gains = RiderGains { max_lean: 2.0, body_lean: 1.0, max_body_lean: 0.1, ..GAINS };
        let mut rider = Rider::new(straight(20.0), gains, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        let c = rider.command(&sensed(10.0, -2.0, 0.0, 3.0), 1e-3);
        let k = 2.0 * 2.0 / 20.0;
        assert!((c.target_roll - (-(9.0 * k / 9.81_f64).atan())).abs() < 1e-14, "{}", c.target_roll);
        assert_eq!(c.target_body_lean, -0.1, "capped at max_body_lean");
        assert_eq!(c.lateral_error, -2.0);
        // Backwards at 3 m/s the preview is as long; fast, it is the speed's.
        let c = rider.command(&sensed(10.0, -2.0, 0.0, -3.0), 1e-3);
        assert!((c.target_roll - (-(9.0 * k / 9.81_f64).atan())).abs() < 1e-14);
        // At 30 m/s, 30 m ahead (the point (40, 0)): k = 4 / 904, and a lean capped at 0.3 rad.
        let gains = RiderGains { max_lean: 0.3, ..GAINS };
        let mut rider = Rider::new(straight(20.0), gains, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        let c = rider.command(&sensed(10.0, -2.0, 0.0, 30.0), 1e-3);
        // (unclamped: -atan(900 k / g) = -0.386 rad)
        assert_eq!(c.target_roll, -0.3);
        let c = rider.command(&sensed(10.0, 2.0, 0.0, 30.0), 1e-3);
        assert_eq!(c.target_roll, 0.3);
    }

    #[test]
    fn the_nearest_sample_is_found_forwards_and_backwards() {
        let mut rider = Rider::new(straight(20.0), GAINS, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        assert_eq!(rider.command(&sensed(50.1, 1.0, 0.0, 20.0), 1e-3).station, 50.0);
        assert_eq!(rider.command(&sensed(20.4, 0.0, 0.0, 20.0), 1e-3).station, 20.5);
        assert_eq!(rider.command(&sensed(-3.0, 0.0, 0.0, 20.0), 1e-3).station, 0.0);
        assert_eq!(rider.command(&sensed(300.0, 0.0, 0.0, 20.0), 1e-3).station, 200.0);
        // Halfway between two samples: going back, the search stops at the
        // first it reaches; going forward, it takes the later one.
        assert_eq!(rider.command(&sensed(99.75, 0.0, 0.0, 20.0), 1e-3).station, 100.0);
        assert_eq!(rider.command(&sensed(100.25, 0.0, 0.0, 20.0), 1e-3).station, 100.5);
        // A lap of a circle of 20 m, whose end is its start: the search goes
        // from where the rider was, so at the start it is the start, not the
        // end; off the path, the sample nearest in both x and y.
        let (r, n) = (20.0, 1257);
        let ds = 2.0 * std::f64::consts::PI * r / (n - 1) as f64;
        let theta = |i: usize| i as f64 * ds / r;
        let lap = Path { ds, x: (0..n).map(|i| r * theta(i).cos()).collect(), y: (0..n).map(|i| r * theta(i).sin()).collect(), speed: vec![20.0; n] };
        let mut rider = Rider::new(lap, GAINS, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        assert_eq!(rider.command(&sensed(r + 0.5, 0.0, 1.5, 20.0), 1e-3).station, 0.0);
        // Outside the circle near its top: the nearest point of the circle is
        // on the ray from its centre, at the angle atan2(21, 0.3) (sample 311).
        let c = rider.command(&sensed(0.3, 21.0, std::f64::consts::PI, 20.0), 1e-3);
        let nearest = (21.0_f64.atan2(0.3) * r / ds).round();
        assert!(nearest == 311.0 && (c.station - nearest * ds).abs() < 1e-12, "{}", c.station);
        // Heading pi there (along the lap, -x) its left is -y: the bike is
        // 21 - y_311 to the right of that sample.
        assert!((c.lateral_error + (21.0 - r * theta(311).sin())).abs() < 1e-12, "{}", c.lateral_error);
    }

    #[test]
    fn the_ride_is_finished_when_the_preview_reaches_the_path_s_end() {
        // 200 m of path; at 15 m/s the preview is 15 m.
        let mut rider = Rider::new(straight(20.0), GAINS, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        assert!(!rider.command(&sensed(184.5, 0.0, 0.0, 15.0), 1e-3).finished);
        assert!(rider.command(&sensed(185.0, 0.0, 0.0, 15.0), 1e-3).finished);
        assert!(rider.command(&sensed(190.0, 0.0, 0.0, 15.0), 1e-3).finished);
    }

    #[test]
    fn the_speed_loop_integrates_only_within_the_torque_limits() {
        // Integral gain 10 N m per (m/s s), proportional 2: 10 m/s slow.
        let gains = RiderGains { speed: 2.0, speed_integral: 10.0, speed_preview: 0.0, ..GAINS };
        let mut rider = Rider::new(straight(20.0), gains, NO_FEEDFORWARD, 9.81, (600.0, 1200.0)).unwrap();
        let slow = sensed(50.0, 0.0, 0.0, 10.0);
        assert_eq!(rider.command(&slow, 1.0).wheel_torque, 20.0 + 100.0);
        assert_eq!(rider.command(&slow, 1.0).wheel_torque, 20.0 + 200.0);
        // A step that asks beyond the drive's 600 N m is not integrated.
        assert_eq!(rider.command(&slow, 100.0).wheel_torque, 20.0 + 10.0 * (20.0 + 1000.0));
        assert_eq!(rider.command(&slow, 1.0).wheel_torque, 20.0 + 300.0);
        // Too fast: braking, integrated while within the brakes' 1200 N m, then 500.
        let fast = sensed(50.0, 0.0, 0.0, 30.0);
        assert_eq!(rider.command(&fast, 5.0).wheel_torque, -20.0 + 10.0 * (30.0 - 50.0));
        assert_eq!(rider.command(&fast, 10.0).wheel_torque, -20.0 + 10.0 * (-20.0 - 100.0), "beyond 1200: not integrated");
        assert_eq!(rider.command(&fast, 1.0).wheel_torque, -20.0 + 10.0 * (-20.0 - 10.0));
        rider.set_brake_limit(500.0);
        assert_eq!(rider.command(&fast, 5.0).wheel_torque, -20.0 + 10.0 * (-30.0 - 50.0), "beyond 500: not integrated");
        assert_eq!(rider.command(&fast, 1.0).wheel_torque, -20.0 + 10.0 * (-30.0 - 10.0));
        // Beyond a limit with the error pulling back: integrated. The drag's
        // feedforward (2 v |v|) asks for 1800 N m of drive at 30 m/s, 10 m/s
        // too fast; riding backwards at 30 m/s, 1800 of brake, 50 m/s slow.
        let ff = SpeedFeedforward { torque_per_acceleration: 0.0, torque_per_speed_squared: 2.0 };
        let gains = RiderGains { speed: 0.0, ..gains };
        let mut rider = Rider::new(straight(20.0), gains, ff, 9.81, (600.0, 1200.0)).unwrap();
        assert_eq!(rider.command(&fast, 1.0).wheel_torque, 1800.0 - 100.0);
        assert_eq!(rider.command(&fast, 1.0).wheel_torque, 1800.0 - 200.0);
        let mut rider = Rider::new(straight(20.0), gains, ff, 9.81, (600.0, 1200.0)).unwrap();
        let backwards = sensed(50.0, 0.0, 0.0, -30.0);
        assert_eq!(rider.command(&backwards, 1.0).wheel_torque, -1800.0 + 500.0);
        assert_eq!(rider.command(&backwards, 1.0).wheel_torque, -1800.0 + 1000.0);
        // At a limit itself the error is still integrated (drive 120, brake 220 N m).
        let gains = RiderGains { speed: 2.0, ..gains };
        let mut rider = Rider::new(straight(20.0), gains, NO_FEEDFORWARD, 9.81, (120.0, 220.0)).unwrap();
        assert_eq!(rider.command(&slow, 1.0).wheel_torque, 20.0 + 100.0, "at the drive's limit: integrated");
        assert_eq!(rider.command(&slow, 1.0).wheel_torque, 20.0 + 200.0, "beyond it: not");
        assert_eq!(rider.command(&slow, 1.0).wheel_torque, 20.0 + 200.0);
        assert_eq!(rider.command(&fast, 3.0).wheel_torque, -20.0 + 10.0 * (10.0 - 30.0), "at the brakes' limit: integrated");
        assert_eq!(rider.command(&fast, 1.0).wheel_torque, -20.0 + 10.0 * (-20.0 - 10.0), "beyond it: not");
        assert_eq!(rider.command(&fast, 1.0).wheel_torque, -20.0 + 10.0 * (-20.0 - 10.0));
    }

    #[test]
    fn the_drag_feedforward_follows_the_direction_of_travel_and_no_grip_stops_the_pace() {
        let ff = SpeedFeedforward { torque_per_acceleration: 0.0, torque_per_speed_squared: 0.2 };
        let gains = RiderGains { speed: 0.0, speed_integral: 0.0, grip_pace: 0.5, ..GAINS };
        let mut rider = Rider::new(straight(20.0), gains, ff, 9.81, (600.0, 1200.0)).unwrap();
        assert!((rider.command(&sensed(50.0, 0.0, 0.0, 10.0), 1e-3).wheel_torque - 20.0).abs() < 1e-12);
        assert!((rider.command(&sensed(50.0, 0.0, 0.0, -10.0), 1e-3).wheel_torque + 20.0).abs() < 1e-12);
        let c = rider.command(&Sensed { grip: -0.2, ..sensed(50.0, 0.0, 0.0, 10.0) }, 1e-3);
        assert_eq!(c.target_speed, 0.0);
    }
}
