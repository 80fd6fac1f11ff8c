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
}
