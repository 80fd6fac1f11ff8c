//! The bike's forces, one call per step: the rider's commands, the tires on
//! the road (contact, load from the tire's radial stiffness and damping,
//! slips, the coupled tire component), the chain drive, the brakes, the
//! aerodynamic drag and lift; written into MuJoCo's `xfrc_applied` (forces
//! at points) and `qfrc_applied` (the steering, brake and upper-body torques).
//!
//! Sign conventions: docs/conventions.md (ISO-W contact frames, world z up).

use schemars::JsonSchema;
use serde::Deserialize;

use super::contact::{contact, Contact, Road, Vec3};
use super::multibody::{BodyStates, Wrench};
use super::rider::{Commands, Path, Rider, RiderGains, Sensed, SpeedFeedforward};
use super::wheels::{Wheel, WheelConfig};
use crate::mechanics::mf::MfInput;
use crate::tire::{TireComponent, TireOutput, WheelState};
use crate::{ConfigError, StepError};

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriveConfig {
    /// The gearbox sprocket's centre in the rear frame body's frame, m: in
    /// the bike's plane (y = 0), where the chain runs.
    pub gearbox_sprocket_centre: Vec3,
    pub gearbox_sprocket_radius: f64,
    pub rear_sprocket_radius: f64,
    /// The largest drive torque at the rear wheel, N m.
    pub max_wheel_torque: f64,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BrakesConfig {
    pub front_share: f64,
    /// The largest brake torque at the front wheel, N m (the rear's in proportion).
    pub max_wheel_torque: f64,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {
    /// CdA and ClA (lift positive up), m^2; air density, kg/m^3.
    pub drag_area: f64,
    pub lift_area: f64,
    pub air_density: f64,
    /// In the rear frame body's frame, m.
    pub centre_of_pressure: Vec3,
}

/// The rider's upper body on its hinge at the hip (about the frame's
/// forward axis), held by the trunk's muscles at the lean asked for
/// (`RiderGains`): `tau = -k (theta - theta*) - c theta'`. The passive part,
/// `-k theta - c theta'`, is the hinge's spring and damper in MuJoCo; the
/// rider adds `k theta*`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UpperBodyConfig {
    pub dof: usize,
    pub qpos: usize,
    /// N m/rad and N m s/rad.
    pub stiffness: f64,
    pub damping: f64,
}

/// Where the bike's parts are in the MuJoCo model, and what the ride needs.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BikeConfig {
    pub front: WheelConfig,
    pub rear: WheelConfig,
    pub rear_frame_body: usize,
    pub steer_dof: usize,
    pub steer_qpos: usize,
    /// qpos addresses of the fork slide and the swingarm hinge.
    pub fork_qpos: usize,
    pub swingarm_qpos: usize,
    /// Their degrees of freedom and damping (N s/m, N m s/rad), for the work ledger.
    pub fork_dof: usize,
    pub swingarm_dof: usize,
    pub fork_damping: f64,
    pub swingarm_damping: f64,
    /// None: the rider is welded to the frame whole.
    pub upper_body: Option<UpperBodyConfig>,
    pub drive: DriveConfig,
    pub brakes: BrakesConfig,
    pub aero: AeroConfig,
    pub path: Path,
    pub gains: RiderGains,
    pub speed_feedforward: SpeedFeedforward,
    /// Air and track temperatures, K, and the road's grip factor (1: the
    /// road the tires' data are for).
    pub t_air: f64,
    pub t_track: f64,
    pub road_grip: f64,
    pub gravity: f64,
    /// A roll beyond this is a crash, rad; so is a path error beyond max_path_error, m.
    pub crash_roll: f64,
    pub max_path_error: f64,
    /// Interval of the recorded channels, s.
    pub record_interval: f64,
}

named_record! {
    /// The vehicle's channels, each record (SI; roll positive leaning right,
    /// steer positive to the left, torques positive about the joint axes).
    pub struct VehicleRecord {
        t: "t",
        x: "x",
        y: "y",
        heading: "heading",
        speed: "speed",
        target_speed: "target_speed",
        roll: "roll",
        target_roll: "target_roll",
        roll_rate: "roll_rate",
        yaw_rate: "yaw_rate",
        steer: "steer",
        steer_rate: "steer_rate",
        steer_torque: "steer_torque",
        drive_torque: "drive_torque",
        brake_torque_front: "brake_torque_front",
        brake_torque_rear: "brake_torque_rear",
        fork_travel: "fork_travel",
        /// The rider's upper body relative to the frame (positive to the right), rad, and the torque holding it, N m.
        body_lean: "body_lean",
        target_body_lean: "target_body_lean",
        body_lean_torque: "body_lean_torque",
        swingarm_angle: "swingarm_angle",
        lateral_error: "lateral_error",
        station: "station",
        vx_world: "vx_world",
        vy_world: "vy_world",
        vz_world: "vz_world",
        /// The centre of mass of the whole bike and rider, m.
        com_x: "com_x",
        com_y: "com_y",
        com_z: "com_z",
    }
}

const N_WHEEL: usize = WheelState::NAMES.len();
const N_TIRE: usize = TireOutput::NAMES.len();

/// Where the work done on the bike is booked (`BikeModel::work`): each
/// tire's slip forces (Fx at the slip point, Fy, and Mz), its normal force
/// and its other moments (Mx, My); the chain on the wheel and on the frame;
/// aero; the rider's steering; the brakes; the rider leaning the upper
/// body; the suspension dampers and the trunk's damping.
pub const WORK_NAMES: [&str; 16] = [
    "tire_front_slip", "tire_front_normal", "tire_front_moments", "tire_rear_slip", "tire_rear_normal", "tire_rear_moments",
    "drive_wheel", "drive_frame", "aero", "steering", "brake_front", "brake_rear", "body_lean", "suspension_front",
    "suspension_rear", "body_lean_damping",
];
const N_WRENCH: usize = 9;
const N_TORQUE: usize = 4;
const N_SOURCES: usize = WORK_NAMES.len();

/// The work of each applied force over the ride, by the trapezoidal rule
/// on its power at the start and at the end of each step (the force held
/// over the step; a damper's power at each state), J.
#[derive(Debug, Clone, Default)]
struct Ledger {
    wrenches: [Wrench; N_WRENCH],
    /// Degree of freedom and generalized force of the steering, brake and
    /// upper-body torques (a rider welded whole: the steering's dof and 0).
    torques: [(usize, f64); N_TORQUE],
    /// Degree of freedom and damping of the suspension's joints and the
    /// upper body's hinge (a rider welded whole: the steering's dof and 0).
    dampers: [(usize, f64); 3],
    power_at_start: [f64; N_SOURCES],
    dt: f64,
    work: [f64; N_SOURCES],
}

impl Ledger {
    fn powers(&self, s: &BodyStates) -> [f64; N_SOURCES] {
        std::array::from_fn(|i| {
            if i < N_WRENCH {
                self.wrenches[i].power(s)
            } else if i < N_WRENCH + N_TORQUE {
                let (d, q) = self.torques[i - N_WRENCH];
                q * s.qvel[d]
            } else {
                let (d, c) = self.dampers[i - N_WRENCH - N_TORQUE];
                -c * s.qvel[d] * s.qvel[d]
            }
        })
    }

    /// Closes the last step at the state it ended in.
    fn close(&mut self, s: &BodyStates) {
        let end = self.powers(s);
        for ((w, start), end) in self.work.iter_mut().zip(self.power_at_start).zip(end) {
            *w += 0.5 * (start + end) * self.dt;
        }
    }

    /// Opens a step of `dt` with the forces now held.
    fn open(&mut self, s: &BodyStates, dt: f64) {
        self.power_at_start = self.powers(s);
        self.dt = dt;
    }
}

/// What `BikeModel::forces_at_contact_slips` gives besides the forces,
/// per wheel (front, rear).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactSlipRates {
    /// The contact slips' rates (kappa', alpha'), 1/s: first-order
    /// relaxation, `|vx| / sigma (slip - slip')` with the relaxation lengths
    /// of the Magic Formula there; 0 in the air.
    pub rates: [[f64; 2]; 2],
    /// The wheel's own (kinematic) slips (kappa, alpha) at the state; 0 in the air.
    pub wheel_slips: [[f64; 2]; 2],
}

/// Passes of the load and the tire's forces at a given slip state (the
/// load-deflection law reads the forces): `forces_at_contact_slips`.
const LOAD_PASSES: usize = 2;

/// Why a ride ended early.
#[derive(Debug, Clone, PartialEq)]
pub struct Crash {
    pub t: f64,
    pub reason: String,
}

/// A wheel with its tire.
struct TiredWheel {
    wheel: Wheel,
    tire: TireComponent,
    state: WheelState,
    /// The last step's forces, for the next step's load (Fx, Fy).
    forces: (f64, f64),
    /// The brake torque of this step, N m.
    brake: f64,
    /// The rolling radius of the slip (effective, at the camber), m.
    rolling_radius: f64,
    /// When its slips last passed SATURATED_SLIP_ANGLE or _RATIO, s.
    saturated_at: f64,
}

impl TiredWheel {
    fn saturated(&self) -> bool {
        self.state.fz > 0.0 && (self.state.slip_angle.abs() > SATURATED_SLIP_ANGLE || self.state.slip_ratio.abs() > SATURATED_SLIP_RATIO)
    }
}

/// How the rider shares a brake torque between the wheels: the brakes'
/// `front_share` at the front, but the rear's share at most the rear's
/// share of the load, so that as the load moves forward the rider eases the
/// rear brake and neither wheel is asked for more of its grip than the other
/// once the rear is the lighter (the ideal distribution, braking forces in
/// proportion to the loads); the total at most what keeps each wheel within
/// its brake's limit at that split.
struct BrakeSplit {
    rear_share: f64,
    largest: f64,
}

impl BrakeSplit {
    fn new(brakes: &BrakesConfig, front_load: f64, rear_load: f64) -> Self {
        let share = brakes.front_share;
        let front_max = brakes.max_wheel_torque;
        let rear_max = if share > 0.0 { front_max * (1.0 - share) / share } else { front_max };
        let (f, r) = (front_load.max(0.0), rear_load.max(0.0));
        let rear_share = if f + r > 0.0 { (1.0 - share).min(r / (f + r)) } else { 1.0 - share };
        let limit = |max: f64, share: f64| if share > 0.0 { max / share } else { f64::INFINITY };
        Self { rear_share, largest: limit(front_max, 1.0 - rear_share).min(limit(rear_max, rear_share)) }
    }

    /// The front and rear brake torques for a total `brake`, N m.
    fn torques(&self, brake: f64) -> (f64, f64) {
        let b = brake.min(self.largest);
        (b * (1.0 - self.rear_share), b * self.rear_share)
    }

    /// The largest total brake torque at this split, N m.
    fn largest(&self) -> f64 {
        self.largest
    }
}

/// Below this load on the other wheel the rider eases off the drive (the
/// front lifting) or the brakes (the rear lifting), in proportion, N.
const LIFT_LOAD: f64 = 150.0;
/// A frame pitched beyond this has flipped over, rad.
const CRASH_PITCH: f64 = 0.8;

/// The slips beyond which a tire counts as saturated, and how long before a
/// fall a saturated tire is named as its cause, s.
const SATURATION_MEMORY: f64 = 1.0;
const SATURATED_SLIP_ANGLE: f64 = 0.2;
const SATURATED_SLIP_RATIO: f64 = 0.3;

pub struct BikeModel {
    cfg: BikeConfig,
    front: TiredWheel,
    rear: TiredWheel,
    rider: Rider,
    road: Road,
    time: f64,
    next_record: f64,
    commands: Commands,
    drive_torque: f64,
    body_lean_torque: f64,
    crash: Option<Crash>,
    /// The rear frame's pitch at the last step, rad (nose up positive).
    pitch: f64,
    ledger: Ledger,
    /// Wall time spent in the rider, in the tires (contact, load, slips,
    /// the coupled components with their thermal steps) and in the rest
    /// (drive, brakes, aero, the ledger, recording), s.
    timing: [f64; 3],
    /// Recorded rows: vehicle, then front and rear wheel state and tire output.
    pub vehicle: Vec<f64>,
    pub tires: [Vec<f64>; 2],
}

impl BikeModel {
    pub const TIRE_CHANNELS: usize = N_WHEEL + N_TIRE;

    pub fn new(cfg: BikeConfig, mut front: TireComponent, mut rear: TireComponent) -> Result<Self, ConfigError> {
        front.set_road_grip(cfg.road_grip).map_err(|e| ConfigError::new("bike.road_grip", &e.message))?;
        rear.set_road_grip(cfg.road_grip).map_err(|e| ConfigError::new("bike.road_grip", &e.message))?;
        let positive = [
            ("drive.gearbox_sprocket_radius", cfg.drive.gearbox_sprocket_radius),
            ("drive.rear_sprocket_radius", cfg.drive.rear_sprocket_radius),
            ("drive.max_wheel_torque", cfg.drive.max_wheel_torque),
            ("brakes.max_wheel_torque", cfg.brakes.max_wheel_torque),
            ("t_air", cfg.t_air),
            ("t_track", cfg.t_track),
            ("gravity", cfg.gravity),
            ("crash_roll", cfg.crash_roll),
            ("max_path_error", cfg.max_path_error),
            ("record_interval", cfg.record_interval),
            ("aero.air_density", cfg.aero.air_density),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::new(&format!("bike.{key}"), "must be finite and positive"));
            }
        }
        let g = cfg.drive.gearbox_sprocket_centre;
        if !(g.iter().all(|v| v.is_finite()) && g[1] == 0.0) {
            return Err(ConfigError::new("bike.drive.gearbox_sprocket_centre", "must be finite and in the bike's plane (y = 0)"));
        }
        if let Some(u) = &cfg.upper_body {
            if !(u.stiffness.is_finite() && u.stiffness > 0.0) {
                return Err(ConfigError::new("bike.upper_body.stiffness", "must be finite and positive"));
            }
            if !(u.damping.is_finite() && u.damping >= 0.0) {
                return Err(ConfigError::new("bike.upper_body.damping", "must be finite and not negative"));
            }
        }
        if !(0.0..=1.0).contains(&cfg.brakes.front_share) {
            return Err(ConfigError::new("bike.brakes.front_share", "must be between 0 and 1"));
        }
        for (key, tire) in [("front", &front), ("rear", &rear)] {
            if tire.mechanics().mf().is_none() {
                return Err(ConfigError::new(&format!("bike.{key}"), "the tire needs a Magic Formula (its load and rolling radius)"));
            }
        }
        let total_brake = BrakeSplit::new(&cfg.brakes, 0.0, 0.0).largest();
        let rider = Rider::new(cfg.path.clone(), cfg.gains, cfg.speed_feedforward, cfg.gravity, (cfg.drive.max_wheel_torque, total_brake))?;
        let wheel = |c: &WheelConfig, key: &str, tire: TireComponent| -> Result<TiredWheel, ConfigError> {
            let state = WheelState { fz: 0.0, vx: 0.0, slip_ratio: 0.0, slip_angle: 0.0, camber: 0.0, t_air: cfg.t_air, t_track: cfg.t_track };
            Ok(TiredWheel { wheel: c.wheel(key)?, tire, state, forces: (0.0, 0.0), brake: 0.0, rolling_radius: 0.0, saturated_at: f64::NEG_INFINITY })
        };
        let front = wheel(&cfg.front, "bike.front", front)?;
        let rear = wheel(&cfg.rear, "bike.rear", rear)?;
        let time = front.tire.time();
        Ok(Self {
            front,
            rear,
            rider,
            road: Road::default(),
            time,
            next_record: time,
            commands: Commands::default(),
            drive_torque: 0.0,
            body_lean_torque: 0.0,
            crash: None,
            pitch: 0.0,
            ledger: Ledger {
                dampers: [
                    (cfg.fork_dof, cfg.fork_damping),
                    (cfg.swingarm_dof, cfg.swingarm_damping),
                    cfg.upper_body.as_ref().map_or((cfg.steer_dof, 0.0), |u| (u.dof, u.damping)),
                ],
                ..Ledger::default()
            },
            timing: [0.0; 3],
            vehicle: Vec::new(),
            tires: [Vec::new(), Vec::new()],
            cfg,
        })
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The number of bodies, degrees of freedom and qpos entries the
    /// model's arrays must have at least (the largest indices it reads, plus one).
    pub fn extent(&self) -> (usize, usize, usize) {
        let c = &self.cfg;
        let bodies = [c.rear_frame_body, self.front.wheel.link.body, self.rear.wheel.link.body].into_iter().max().unwrap_or(0);
        let lean = c.upper_body.as_ref().map_or((0, 0), |u| (u.dof, u.qpos));
        let dofs = [c.steer_dof, c.fork_dof, c.swingarm_dof, lean.0, self.front.wheel.link.spin_dof, self.rear.wheel.link.spin_dof].into_iter().max().unwrap_or(0);
        let qpos = [c.steer_qpos, c.fork_qpos, c.swingarm_qpos, lean.1].into_iter().max().unwrap_or(0);
        (bodies + 1, dofs + 1, qpos + 1)
    }

    pub fn crash(&self) -> Option<&Crash> {
        self.crash.as_ref()
    }

    pub fn tire(&self, rear: bool) -> &TireComponent {
        if rear { &self.rear.tire } else { &self.front.tire }
    }

    /// Wall time spent so far in the rider, the tires and the rest, s.
    pub fn timing(&self) -> [f64; 3] {
        self.timing
    }

    /// The work of each applied force so far (WORK_NAMES), J.
    pub fn work(&self) -> [f64; N_SOURCES] {
        self.ledger.work
    }

    pub fn path_length(&self) -> f64 {
        self.rider.path().length()
    }

    pub fn station(&self) -> f64 {
        self.commands.station
    }

    /// The rider's preview has reached the path's end.
    pub fn finished(&self) -> bool {
        self.commands.finished
    }

    /// What the rider senses, and the frame's pitch.
    fn sensed(&self, s: &BodyStates) -> (Sensed, f64) {
        let b = self.cfg.rear_frame_body;
        let m = &s.xmat[9 * b..9 * b + 9];
        let (forward, left) = ([m[0], m[3], m[6]], [m[1], m[4], m[7]]);
        let heading = forward[1].atan2(forward[0]);
        let roll = left[2].clamp(-1.0, 1.0).asin();
        let rear = self.rear.wheel.link.body;
        let p = [s.xpos[3 * rear], s.xpos[3 * rear + 1], s.xpos[3 * rear + 2]];
        let v = s.point_velocity(rear, p);
        let w = s.angular_velocity(b);
        let sensed = Sensed {
            x: p[0],
            y: p[1],
            heading,
            speed: v[0] * heading.cos() + v[1] * heading.sin(),
            roll,
            roll_rate: w[0] * forward[0] + w[1] * forward[1] + w[2] * forward[2],
            steer_rate: s.qvel[self.cfg.steer_dof],
            grip: self.front.tire.output().state.grip.min(self.rear.tire.output().state.grip),
        };
        (sensed, forward[2].clamp(-1.0, 1.0).asin())
    }

    /// The bike's forces over the next step `dt`: rider, tires (stepped by
    /// `dt`), drive, brakes and aero, into `qfrc_applied` and
    /// `xfrc_applied` (the rows and entries it owns are overwritten).
    pub fn step(&mut self, s: &BodyStates, qpos: &[f64], qfrc_applied: &mut [f64], xfrc_applied: &mut [f64], dt: f64) -> Result<Option<&Crash>, StepError> {
        if self.crash.is_some() {
            return Ok(self.crash.as_ref());
        }
        if s.qvel.iter().chain(s.xpos.iter()).any(|v| !v.is_finite()) {
            self.crash = Some(Crash { t: self.time, reason: "the multibody state is no longer finite (it diverged)".into() });
            return Ok(self.crash.as_ref());
        }
        let start = std::time::Instant::now();
        self.ledger.close(s);
        let (sensed, pitch) = self.sensed(s);
        self.pitch = pitch;
        // The brakes' split at the loads now, and the most they give there (the speed loop's wind-up limit).
        let split = BrakeSplit::new(&self.cfg.brakes, self.front.state.fz, self.rear.state.fz);
        self.rider.set_brake_limit(split.largest());
        self.commands = self.rider.command(&sensed, dt);
        let rider_done = std::time::Instant::now();
        let frame = self.cfg.rear_frame_body;
        for body in [frame, self.front.wheel.link.body, self.rear.wheel.link.body] {
            xfrc_applied[6 * body..6 * body + 6].fill(0.0);
        }
        // The rider's wheel torque: the drive at the rear, or both brakes.
        // A rider feels a wheel go light: less drive as the front lifts, less brake as the rear does.
        let u = self.commands.wheel_torque;
        let ease = |fz: f64| (fz / LIFT_LOAD).clamp(0.0, 1.0);
        self.drive_torque = u.clamp(0.0, self.cfg.drive.max_wheel_torque) * ease(self.front.state.fz);
        let brake = (-u).max(0.0) * ease(self.rear.state.fz);
        (self.front.brake, self.rear.brake) = split.torques(brake);
        let mut contacts = [None, None];
        let mut brakes = [(0, 0.0); 2];
        for (i, w) in [&mut self.front, &mut self.rear].into_iter().enumerate() {
            let (c, wrenches) = step_tire(w, s, &self.road, dt)?;
            contacts[i] = c;
            self.ledger.wrenches[3 * i..3 * i + 3].copy_from_slice(&wrenches);
            let dof = w.wheel.link.spin_dof;
            brakes[i] = (dof, -w.brake * s.qvel[dof].clamp(-1.0, 1.0));
        }
        let tires_done = std::time::Instant::now();
        let [wheel, frame] = self.drive(s);
        let aero = self.aero(s);
        self.ledger.wrenches[6..].copy_from_slice(&[wheel, frame, aero]);
        let lean = match &self.cfg.upper_body {
            Some(u) => {
                self.body_lean_torque = -u.stiffness * (qpos[u.qpos] - self.commands.target_body_lean) - u.damping * s.qvel[u.dof];
                (u.dof, u.stiffness * self.commands.target_body_lean)
            }
            None => (self.cfg.steer_dof, 0.0),
        };
        self.ledger.torques = [(self.cfg.steer_dof, self.commands.steer_torque), brakes[0], brakes[1], lean];
        for w in &self.ledger.wrenches {
            w.add_to(xfrc_applied);
        }
        for (dof, _) in self.ledger.torques {
            qfrc_applied[dof] = 0.0;
        }
        for (dof, q) in self.ledger.torques {
            qfrc_applied[dof] += q;
        }
        self.ledger.open(s, dt);
        self.time += dt;
        if self.time >= self.next_record - 1e-9 * dt {
            self.record(s, qpos, &sensed);
            self.next_record += self.cfg.record_interval;
        }
        self.check_crash(&sensed, &contacts);
        let end = std::time::Instant::now();
        self.timing[0] += (rider_done - start).as_secs_f64();
        self.timing[1] += (tires_done - rider_done).as_secs_f64();
        self.timing[2] += (end - tires_done).as_secs_f64();
        Ok(self.crash.as_ref())
    }

    /// The forces of the bike without its rider, at a state of its
    /// multibody and of its tires' contact slips: what a linearization of
    /// the running bike differentiates. Each tire's Magic Formula (its mode,
    /// and the grip and pressure the tire has now: the thermal state frozen)
    /// evaluated at the wheel's load, camber, speed and spin with the contact
    /// slips `contact_slips` (front, rear: kappa', alpha') in place of the
    /// wheel's; the chain's pull for the drive torque `wheel_torque` at the
    /// rear wheel (N m, 0 or more); aero. No steering torque, no brakes, no
    /// upper-body command: `qfrc_applied` is the caller's (zero for the
    /// open-loop bike). Into `xfrc_applied` (the rows of the frame and the
    /// wheels are overwritten); nothing is stepped or recorded.
    pub fn forces_at_contact_slips(&self, s: &BodyStates, contact_slips: [[f64; 2]; 2], wheel_torque: f64, xfrc_applied: &mut [f64]) -> Result<ContactSlipRates, StepError> {
        let t = self.time;
        if s.qvel.iter().chain(s.xpos.iter()).chain(contact_slips.iter().flatten()).any(|v| !v.is_finite()) {
            return Err(StepError { t, message: "the state is not finite".into() });
        }
        if !(wheel_torque.is_finite() && wheel_torque >= 0.0) {
            return Err(StepError { t, message: format!("wheel_torque = {wheel_torque}: a drive torque, finite and 0 or more") });
        }
        let frame = self.cfg.rear_frame_body;
        for body in [frame, self.front.wheel.link.body, self.rear.wheel.link.body] {
            xfrc_applied[6 * body..6 * body + 6].fill(0.0);
        }
        let mut out = ContactSlipRates::default();
        for (i, w) in [&self.front, &self.rear].into_iter().enumerate() {
            let slips = (contact_slips[i][0], contact_slips[i][1]);
            // The load-deflection law reads the tire's Fx and Fy (Q_FCX,
            // Q_FCY): the load on no forces, then on the forces found there
            // (exact when those terms are 0, as for the shipped tires; a ride
            // reads the last step's).
            let mut forces = (0.0, 0.0);
            let mut eval = None;
            for _ in 0..LOAD_PASSES {
                let on = wheel_on_road(w, s, &self.road, forces)?;
                let o = if on.contact.is_some() && on.fz > 0.0 {
                    let o = w.tire.mf_at_contact_slips(&on.state, slips).ok_or_else(|| StepError {
                        t,
                        message: "the tire's mechanics have no contact slips (a brush): only a Magic Formula tire is linearized".into(),
                    })?;
                    forces = (o.fx, o.fy);
                    Some(o)
                } else {
                    None
                };
                eval = Some((on, o));
            }
            let Some((on, o)) = eval else { unreachable!("LOAD_PASSES > 0") };
            let Some(o) = o else { continue };
            let state = on.state;
            let v = state.vx.abs();
            let rate = |slip: f64, contact: f64, sigma: f64| if sigma > 0.0 { v / sigma * (slip - contact) } else { 0.0 };
            out.rates[i] = [rate(state.slip_ratio, slips.0, o.sigma_x), rate(state.slip_angle, slips.1, o.sigma_y)];
            out.wheel_slips[i] = [state.slip_ratio, state.slip_angle];
            for wrench in tire_wrenches(s, w.wheel.link.body, &on, TireForces { fx: o.fx, fy: o.fy, mx: o.mx, my: o.my, mz: o.mz }) {
                wrench.add_to(xfrc_applied);
            }
        }
        let chain = chain_pull(s, self.rear.wheel.link.body, frame, &self.cfg.drive, wheel_torque);
        for wrench in chain.iter().chain([&self.aero(s)]) {
            wrench.add_to(xfrc_applied);
        }
        Ok(out)
    }

    /// The chain's pull along its upper run, from the rear sprocket's top
    /// to the gearbox sprocket's: on the rear wheel at the one, on the
    /// frame at the other.
    fn drive(&self, s: &BodyStates) -> [Wrench; 2] {
        chain_pull(s, self.rear.wheel.link.body, self.cfg.rear_frame_body, &self.cfg.drive, self.drive_torque)
    }

    fn aero(&self, s: &BodyStates) -> Wrench {
        let a = &self.cfg.aero;
        let frame = self.cfg.rear_frame_body;
        let m = &s.xmat[9 * frame..9 * frame + 9];
        let c = a.centre_of_pressure;
        let fp = [s.xpos[3 * frame], s.xpos[3 * frame + 1], s.xpos[3 * frame + 2]];
        let p: Vec3 = std::array::from_fn(|i| fp[i] + m[3 * i] * c[0] + m[3 * i + 1] * c[1] + m[3 * i + 2] * c[2]);
        let v = s.point_velocity(frame, p);
        let speed = norm(v);
        let q = 0.5 * a.air_density * speed;
        let f = [-q * a.drag_area * v[0], -q * a.drag_area * v[1], -q * a.drag_area * v[2] + q * speed * a.lift_area];
        Wrench::at_point(s, frame, f, p)
    }

    fn record(&mut self, s: &BodyStates, qpos: &[f64], sensed: &Sensed) {
        let frame = self.cfg.rear_frame_body;
        let w = s.angular_velocity(frame);
        let v = s.point_velocity(self.rear.wheel.link.body, [s.xpos[3 * self.rear.wheel.link.body], s.xpos[3 * self.rear.wheel.link.body + 1], s.xpos[3 * self.rear.wheel.link.body + 2]]);
        let c = &self.commands;
        let r = VehicleRecord {
            t: self.time,
            x: sensed.x,
            y: sensed.y,
            heading: sensed.heading,
            speed: sensed.speed,
            target_speed: c.target_speed,
            roll: sensed.roll,
            target_roll: c.target_roll,
            roll_rate: sensed.roll_rate,
            yaw_rate: w[2],
            steer: qpos[self.cfg.steer_qpos],
            steer_rate: sensed.steer_rate,
            steer_torque: c.steer_torque,
            drive_torque: self.drive_torque,
            brake_torque_front: self.front.brake,
            brake_torque_rear: self.rear.brake,
            fork_travel: qpos[self.cfg.fork_qpos],
            body_lean: self.cfg.upper_body.as_ref().map_or(0.0, |u| qpos[u.qpos]),
            target_body_lean: c.target_body_lean,
            body_lean_torque: self.body_lean_torque,
            swingarm_angle: qpos[self.cfg.swingarm_qpos],
            lateral_error: c.lateral_error,
            station: c.station,
            vx_world: v[0],
            vy_world: v[1],
            vz_world: v[2],
            com_x: s.root_com[0],
            com_y: s.root_com[1],
            com_z: s.root_com[2],
        };
        self.vehicle.extend_from_slice(&r.as_array());
        for (rec, w) in self.tires.iter_mut().zip([&self.front, &self.rear]) {
            rec.extend_from_slice(&w.state.as_array());
            rec.extend_from_slice(&w.tire.output().as_array());
        }
    }

    fn check_crash(&mut self, sensed: &Sensed, contacts: &[Option<Contact>; 2]) {
        for w in [&mut self.front, &mut self.rear] {
            if w.saturated() {
                w.saturated_at = self.time;
            }
        }
        let now = self.time;
        let saturated = |w: &TiredWheel| now - w.saturated_at <= SATURATION_MEMORY;
        let reason = if sensed.roll.abs() > self.cfg.crash_roll || contacts.iter().any(|c| c.is_none()) {
            let cause = match (saturated(&self.front), saturated(&self.rear)) {
                (true, true) => "both tires saturated",
                (true, false) => "front tire saturated",
                (false, true) => "rear tire saturated",
                (false, false) => "lost balance (capsize)",
            };
            Some(format!("fell over at {:.0} deg of roll: {cause}", sensed.roll.to_degrees()))
        } else if self.pitch.abs() > CRASH_PITCH {
            Some(format!("flipped over at {:.0} deg of pitch", self.pitch.to_degrees()))
        } else if self.commands.lateral_error.abs() > self.cfg.max_path_error {
            Some(format!("left the path by {:.1} m", self.commands.lateral_error.abs()))
        } else if !sensed.speed.is_finite() {
            Some("the state is no longer finite".to_string())
        } else {
            None
        };
        if let Some(reason) = reason {
            self.crash = Some(Crash { t: self.time, reason });
        }
    }
}

/// A wheel on the road at the state: its contact (None: the wheel lies
/// flat), load, rolling radius and the wheel state its tire sees.
struct OnRoad {
    contact: Option<Contact>,
    /// The wheel's centre, m.
    centre: Vec3,
    fz: f64,
    /// The rolling radius of the slip (effective, at the camber), m; the
    /// wheel's last one in the air.
    rolling_radius: f64,
    state: WheelState,
}

/// A wheel's contact with the road, its load from the tire's radial
/// stiffness and damping (its Magic Formula, the load-deflection law reading
/// the tire's forces `forces`, Fx and Fy) at the wheel's spin, and its slips
/// at the effective rolling radius.
fn wheel_on_road(w: &TiredWheel, s: &BodyStates, road: &Road, forces: (f64, f64)) -> Result<OnRoad, StepError> {
    let pose = s.wheel(w.wheel.link);
    let c = contact(&w.wheel.geometry, &pose, road);
    let p_gauge = w.tire.output().state.p_gauge;
    let Some(mf) = w.tire.mechanics().mf() else {
        return Err(StepError { t: w.tire.time(), message: "the tire has no Magic Formula".into() });
    };
    Ok(match &c {
        Some(c) => {
            let u = MfInput { fz: 0.0, kappa: 0.0, alpha: 0.0, gamma: c.camber, vx: c.vx, pressure: p_gauge, omega: Some(c.spin) };
            let fz = mf.normal_load(&u, c.deflection, c.rate, forces.0, forces.1);
            // The Magic Formula's effective rolling radius, less what the
            // crown's camber takes off the rolling radius.
            let re = mf.effective_radius(fz, p_gauge, c.spin) - c.camber_radius_drop(w.wheel.geometry.crown_radius);
            let state = WheelState { fz, vx: c.vx, slip_ratio: c.slip_ratio(re), slip_angle: c.slip_angle(), camber: c.camber, ..w.state };
            OnRoad { contact: Some(*c), centre: pose.centre, fz, rolling_radius: re, state }
        }
        None => OnRoad { contact: None, centre: pose.centre, fz: 0.0, rolling_radius: w.rolling_radius, state: WheelState { fz: 0.0, ..w.state } },
    })
}

/// What a tire gives the wheel: forces Fx, Fy and moments Mx, My, Mz in the contact frame.
#[derive(Debug, Clone, Copy, Default)]
struct TireForces {
    fx: f64,
    fy: f64,
    mx: f64,
    my: f64,
    mz: f64,
}

/// The tire's forces on the wheel as wrenches: its slip forces, its normal
/// force and its other moments (none in the air or unloaded).
fn tire_wrenches(s: &BodyStates, body: usize, on: &OnRoad, o: TireForces) -> [Wrench; 3] {
    let none = Wrench { body, ..Default::default() };
    match (&on.contact, on.fz > 0.0) {
        (Some(c), true) => {
            // Fz and Fy at the contact point; Fx at the slip point, moved from
            // it along the wheel's radial direction to the rolling radius from
            // the axle (Re exceeds the loaded radius: a little below the
            // road): the point whose velocity is the longitudinal slip velocity
            // vx - omega Re (Pacejka 2012, sec. 2.2), so that the work of Fx is
            // the slip's.
            let depth: f64 = (0..3).map(|i| (c.point[i] - on.centre[i]) * c.radial[i]).sum();
            let slip_point: Vec3 = std::array::from_fn(|i| c.point[i] - (depth - on.rolling_radius) * c.radial[i]);
            let fx = Wrench::at_point(s, body, std::array::from_fn(|i| o.fx * c.x[i]), slip_point);
            let fy = Wrench::at_point(s, body, std::array::from_fn(|i| o.fy * c.y[i]), c.point).with_couple(std::array::from_fn(|i| o.mz * c.z[i]));
            let slip = Wrench { force: std::array::from_fn(|i| fx.force[i] + fy.force[i]), torque: std::array::from_fn(|i| fx.torque[i] + fy.torque[i]), body };
            let normal = Wrench::at_point(s, body, std::array::from_fn(|i| on.fz * c.z[i]), c.point);
            [slip, normal, none.with_couple(std::array::from_fn(|i| o.mx * c.x[i] + o.my * c.y[i]))]
        }
        _ => [none; 3],
    }
}

/// One wheel's tire over the step: the wheel on the road (load on the last
/// step's forces), the tire component stepped; its slip forces, its normal
/// force and its other moments, as wrenches.
fn step_tire(w: &mut TiredWheel, s: &BodyStates, road: &Road, dt: f64) -> Result<(Option<Contact>, [Wrench; 3]), StepError> {
    let on = wheel_on_road(w, s, road, w.forces)?;
    w.state = on.state;
    w.rolling_radius = on.rolling_radius;
    let normal_spin = on.contact.map(|c| {
        let om = s.angular_velocity(w.wheel.link.body);
        om[0] * c.z[0] + om[1] * c.z[1] + om[2] * c.z[2]
    });
    let o = w.tire.step_spinning(&w.state, normal_spin, dt)?.mechanics;
    w.forces = (o.fx, o.fy);
    let forces = TireForces { fx: o.fx, fy: o.fy, mx: o.mx, my: o.my, mz: o.mz };
    Ok((on.contact, tire_wrenches(s, w.wheel.link.body, &on, forces)))
}

/// The chain's pull for a drive torque `torque` at the rear wheel, along
/// its upper run: the common tangent over the rear sprocket (on the axle of
/// body `rear`) and the gearbox sprocket (a point of body `frame`), tension
/// `torque / r_rear`, on the wheel at the one tangent point and on the frame
/// at the other.
fn chain_pull(s: &BodyStates, rear: usize, frame: usize, d: &DriveConfig, torque: f64) -> [Wrench; 2] {
    if torque == 0.0 {
        return [Wrench { body: rear, ..Default::default() }, Wrench { body: frame, ..Default::default() }];
    }
    let axle = [s.xpos[3 * rear], s.xpos[3 * rear + 1], s.xpos[3 * rear + 2]];
    let m = &s.xmat[9 * frame..9 * frame + 9];
    let g = d.gearbox_sprocket_centre;
    let fp = [s.xpos[3 * frame], s.xpos[3 * frame + 1], s.xpos[3 * frame + 2]];
    let gear: Vec3 = std::array::from_fn(|i| fp[i] + m[3 * i] * g[0] + m[3 * i + 1] * g[1] + m[3 * i + 2] * g[2]);
    let left = [m[1], m[4], m[7]];
    let dv: Vec3 = std::array::from_fn(|i| gear[i] - axle[i]);
    let dist = norm(dv);
    let u: Vec3 = std::array::from_fn(|i| dv[i] / dist);
    let up = cross(u, left);
    // The tangent's normal n: d.n = r_rear - r_gear, so that both circles touch the line.
    let sin_b = ((d.rear_sprocket_radius - d.gearbox_sprocket_radius) / dist).clamp(-1.0, 1.0);
    let cos_b = (1.0 - sin_b * sin_b).sqrt();
    let n: Vec3 = std::array::from_fn(|i| cos_b * up[i] + sin_b * u[i]);
    let t1: Vec3 = std::array::from_fn(|i| axle[i] + d.rear_sprocket_radius * n[i]);
    let t2: Vec3 = std::array::from_fn(|i| gear[i] + d.gearbox_sprocket_radius * n[i]);
    let run: Vec3 = std::array::from_fn(|i| t2[i] - t1[i]);
    let len = norm(run);
    let tension = torque / d.rear_sprocket_radius;
    let f: Vec3 = std::array::from_fn(|i| tension * run[i] / len);
    [Wrench::at_point(s, rear, f, t1), Wrench::at_point(s, frame, [-f[0], -f[1], -f[2]], t2)]
}

fn norm(a: Vec3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::mf::Mode;

    /// A bike of four bodies (world, frame, front and rear wheel, each
    /// wheel its own body), both wheels on the fixture tire, running
    /// straight at `V` along x with each wheel pressed 6 mm into the road
    /// and spinning at `omega` (rad/s, front and rear); no rider commands.
    const V: f64 = 20.0;
    const R0: f64 = 0.3149;

    #[test]
    fn the_rear_brake_eases_to_the_rears_share_of_the_load() {
        // 70 % at the front, 800 N m there at most (the rear's 343 N m): by hand.
        let brakes = BrakesConfig { front_share: 0.7, max_wheel_torque: 800.0 };
        let rear_max = 800.0 * 0.3 / 0.7;
        // The rear carrying more than 30 % of the load: the set split, to 800 / 0.7 N m in all.
        let even = BrakeSplit::new(&brakes, 1000.0, 1000.0);
        let (f, r) = even.torques(500.0);
        assert!((f - 350.0).abs() < 1e-12 && (r - 150.0).abs() < 1e-12, "{f} {r}");
        assert!((even.largest() - 800.0 / 0.7).abs() < 1e-9);
        let (f, r) = even.torques(5000.0);
        assert!((f - 800.0).abs() < 1e-9 && (r - rear_max).abs() < 1e-9, "{f} {r}");
        // The rear carrying 10 %: 10 % of the brake there; the front's limit caps the total at 800 / 0.9.
        let forward = BrakeSplit::new(&brakes, 1800.0, 200.0);
        let (f, r) = forward.torques(500.0);
        assert!((f - 450.0).abs() < 1e-12 && (r - 50.0).abs() < 1e-12, "{f} {r}");
        assert!((forward.largest() - 800.0 / 0.9).abs() < 1e-9);
        let (f, r) = forward.torques(5000.0);
        assert!((f - 800.0).abs() < 1e-9 && (r - 800.0 / 9.0).abs() < 1e-9, "{f} {r}");
        // The rear in the air: all at the front; both in the air: the set split.
        let (f, r) = BrakeSplit::new(&brakes, 1500.0, 0.0).torques(500.0);
        assert!(f == 500.0 && r == 0.0);
        let (f, r) = BrakeSplit::new(&brakes, 0.0, 0.0).torques(500.0);
        assert!((f - 350.0).abs() < 1e-12 && (r - 150.0).abs() < 1e-12);
    }

    fn bike() -> BikeModel {
        bike_with(bike_config())
    }

    fn tire() -> TireComponent {
        use crate::tire::testing::{config, mf, thermal};
        TireComponent::new(thermal(0.1), config(mf(true), true)).unwrap()
    }

    fn bike_with(cfg: BikeConfig) -> BikeModel {
        BikeModel::new(cfg, tire(), tire()).unwrap()
    }

    fn bike_config() -> BikeConfig {
        let wheel = |body: usize, spin_dof: usize| serde_json::json!({"body": body, "spin_dof": spin_dof, "unloaded_radius": R0, "crown_radius": 0.09});
        let n = 2001;
        let cfg = serde_json::json!({
            "front": wheel(2, 9), "rear": wheel(3, 10), "rear_frame_body": 1,
            "steer_dof": 6, "steer_qpos": 7, "fork_qpos": 8, "swingarm_qpos": 9, "fork_dof": 7, "swingarm_dof": 8,
            "fork_damping": 0.0, "swingarm_damping": 0.0, "upper_body": null,
            "drive": {"gearbox_sprocket_centre": [0.2, 0.0, 0.0], "gearbox_sprocket_radius": 0.035, "rear_sprocket_radius": 0.11, "max_wheel_torque": 600.0},
            "brakes": {"front_share": 0.7, "max_wheel_torque": 800.0},
            "aero": {"drag_area": 0.3, "lift_area": 0.0, "air_density": 1.225, "centre_of_pressure": [0.0, 0.0, 0.0]},
            "path": {"ds": 0.1, "x": (0..n).map(|i| 0.1 * i as f64).collect::<Vec<_>>(), "y": vec![0.0; n], "speed": vec![V; n]},
            "gains": {"preview": 1.0, "min_preview_distance": 4.0, "roll": 0.0, "roll_rate": 0.0, "steer_rate": 0.0, "speed": 0.0,
                      "speed_integral": 0.0, "speed_preview": 0.5, "max_lean": 1.0, "body_lean": 0.0, "max_body_lean": 0.5, "grip_pace": 0.0},
            "speed_feedforward": {"torque_per_acceleration": 0.0, "torque_per_speed_squared": 0.0},
            "t_air": 298.15, "t_track": 308.15, "road_grip": 1.0, "gravity": 9.81, "crash_roll": 1.2, "max_path_error": 5.0,
            "record_interval": 0.01,
        });
        serde_json::from_value(cfg).unwrap()
    }

    /// The state arrays (xpos, xipos, xmat, cvel, qvel) of that bike, the
    /// rear wheel `rear_lift` m above where it is pressed in.
    fn states(omega: [f64; 2], rear_lift: f64) -> [Vec<f64>; 5] {
        let h = R0 - 0.006;
        let xpos = vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.65, 0.0, h, -0.65, 0.0, h + rear_lift];
        let eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let xmat: Vec<f64> = (0..4).flat_map(|_| eye).collect();
        // cvel: [w; v of the body's point at the root's centre of mass (0, 0, 0.5)].
        let mut cvel = vec![0.0; 24];
        cvel[9] = V;
        for (body, w) in [(2, omega[0]), (3, omega[1])] {
            let r = [0.0 - xpos[3 * body], 0.0, 0.5 - xpos[3 * body + 2]];
            cvel[6 * body + 1] = w;
            // v_c + w x r with w = (0, w, 0): (w r_z, 0, -w r_x).
            cvel[6 * body + 3] = V + w * r[2];
            cvel[6 * body + 5] = -w * r[0];
        }
        let mut qvel = vec![0.0; 12];
        qvel[0] = V;
        qvel[9] = omega[0];
        qvel[10] = omega[1];
        [xpos.clone(), xpos, xmat, cvel, qvel]
    }

    fn body_states(a: &[Vec<f64>; 5]) -> BodyStates<'_> {
        BodyStates { xpos: &a[0], xipos: &a[1], xmat: &a[2], cvel: &a[3], root_com: [0.0, 0.0, 0.5], qvel: &a[4] }
    }

    /// At the contact slips the wheels have, the rates are zero and the
    /// forces are those the ride's step gives once its tires have relaxed
    /// (the same state held); a contact slip offset relaxes at |vx| / sigma
    /// with sigma = Kxk / Cx and Kya / Cy of the Magic Formula at the load;
    /// a wheel in the air has no force and no rate.
    #[test]
    fn forces_at_the_contact_slips_are_the_relaxed_tires_and_the_offsets_relax_at_vx_over_sigma() {
        let mut b = bike();
        let a = states([V / 0.31 * 1.002, V / 0.31 * 1.01], 0.0);
        let s = body_states(&a);
        // The rows of the frame and the wheels are overwritten, the world's left.
        let mut xfrc = vec![7.0; 24];
        let out = b.forces_at_contact_slips(&s, [[0.0; 2]; 2], 0.0, &mut xfrc).unwrap();
        let aero = b.aero(&s);
        assert_eq!(&xfrc[..6], &[7.0; 6]);
        assert_eq!(&xfrc[6..12], &[aero.force, aero.torque].concat()[..], "the frame: aero alone, no drive");
        let slips = out.wheel_slips;
        assert!(slips[0][0] > 0.0 && slips[1][0] > slips[0][0] && slips[0][1] == 0.0 && slips[1][1] == 0.0, "{slips:?}");
        let at = b.forces_at_contact_slips(&s, slips, 0.0, &mut xfrc).unwrap();
        assert_eq!(at.rates, [[0.0; 2]; 2]);
        assert_eq!(at.wheel_slips, slips);
        // The ride's step at the same state, many times: its tires start at the wheel's slips.
        let (mut qfrc, mut ride) = (vec![0.0; 11], vec![0.0; 24]);
        for _ in 0..20 {
            b.step(&s, &[0.0; 12], &mut qfrc, &mut ride, 1e-3).unwrap();
        }
        for i in 12..24 {
            assert!((ride[i] - xfrc[i]).abs() <= 1e-9 * xfrc[i].abs().max(1.0), "entry {i}: {} vs {}", ride[i], xfrc[i]);
        }
        assert!(xfrc[14] > 500.0 && xfrc[12] > 10.0, "the front carries load and is driven by its slip: {:?}", &xfrc[12..18]);
        // Offsets: each contact slip relaxes towards the wheel's at |vx| / sigma.
        let (dk, da) = (0.01, 0.02);
        let off = b.forces_at_contact_slips(&s, [[slips[0][0] + dk, da], [slips[1][0], -da]], 0.0, &mut xfrc).unwrap();
        // sigma at each wheel's load (its spin enters the load law).
        let sigma = |i: usize| {
            let mf = b.tire(i == 1).mechanics().mf().unwrap();
            let u = MfInput { fz: 0.0, kappa: 0.0, alpha: 0.0, gamma: 0.0, vx: V, pressure: b.tire(i == 1).output().state.p_gauge, omega: Some(a[4][9 + i]) };
            let fz = mf.normal_load(&u, 0.006, 0.0, 0.0, 0.0);
            let (kxk, kya, _) = mf.slip_stiffnesses(&MfInput::at(fz, V, u.pressure), Mode::default());
            let p = mf.params();
            (kxk / p.longitudinal_stiffness, -kya / p.lateral_stiffness)
        };
        let ((sx, sy), (_, sy_rear)) = (sigma(0), sigma(1));
        assert!((off.rates[0][0] / (-V / sx * dk) - 1.0).abs() < 1e-9, "{:?}; sigma_x {sx}", off.rates);
        assert!((off.rates[0][1] / (-V / sy * da) - 1.0).abs() < 1e-9, "{:?}; sigma_y {sy}", off.rates);
        assert!((off.rates[1][1] / (V / sy_rear * da) - 1.0).abs() < 1e-9 && off.rates[1][0] == 0.0, "{:?}", off.rates);
        // The rear wheel lifted 1 cm: in the air.
        let a = states([V / 0.31, V / 0.31], 0.01);
        let air = b.forces_at_contact_slips(&body_states(&a), [[0.01, 0.02]; 2], 0.0, &mut xfrc).unwrap();
        assert_eq!((air.rates[1], air.wheel_slips[1]), ([0.0; 2], [0.0; 2]));
        assert_eq!(&xfrc[18..24], &[0.0; 6]);
        assert!(air.rates[0][0] != 0.0);
        // Only a drive torque.
        assert!(b.forces_at_contact_slips(&s, slips, -1.0, &mut xfrc).is_err());
    }

    /// A frame at the origin (world axes), the rear axle 0.5 m behind and
    /// 0.1 m below the gearbox sprocket: the pull lies along a line tangent
    /// to both sprockets, above them, pulling the wheel's top forward: the
    /// torque about the axle is the drive torque about +y (rolling forward),
    /// and the frame gets the opposite force.
    #[test]
    fn the_chain_pulls_along_the_upper_tangent_and_drives_the_wheel_forward() {
        let xpos = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.3];
        let eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let xmat: Vec<f64> = eye.iter().chain(&eye).chain(&eye).copied().collect();
        let s = BodyStates { xpos: &xpos, xmat: &xmat, xipos: &xpos, cvel: &[0.0; 18], root_com: [0.0; 3], qvel: &[] };
        let d = DriveConfig { gearbox_sprocket_centre: [0.0, 0.0, 0.4], gearbox_sprocket_radius: 0.035, rear_sprocket_radius: 0.11, max_wheel_torque: 600.0 };
        let [wheel, frame] = chain_pull(&s, 2, 1, &d, 300.0);
        let f = wheel.force;
        assert!((norm(f) - 300.0 / 0.11).abs() < 1e-9, "{f:?}");
        assert!(f[0] > 0.0 && f[1] == 0.0, "forward, in the bike's plane: {f:?}");
        // Tangent to both circles: each centre is its radius from the line.
        let dir: Vec3 = std::array::from_fn(|i| f[i] / norm(f));
        let dist = |c: Vec3, p: Vec3| norm(cross(dir, std::array::from_fn(|i| c[i] - p[i])));
        // A point of the line: the foot of the perpendicular from the axle
        // (the wheel's centre of mass), which the torque about it locates.
        let axle = [-0.5, 0.0, 0.3];
        let foot = cross(dir, wheel.torque);
        let tangent: Vec3 = std::array::from_fn(|i| axle[i] + foot[i] / norm(f));
        assert!((dist(axle, tangent) - 0.11).abs() < 1e-12);
        assert!((dist([0.0, 0.0, 0.4], tangent) - 0.035).abs() < 1e-12);
        // The torque about the axle: +300 about y, the wheel driven forward.
        assert!((wheel.torque[1] - 300.0).abs() < 1e-9 && wheel.torque[0].abs() < 1e-12 && wheel.torque[2].abs() < 1e-12, "{:?}", wheel.torque);
        assert_eq!(frame.force, [-f[0], -f[1], -f[2]]);
        assert_eq!(chain_pull(&s, 2, 1, &d, 0.0)[0].force, [0.0; 3]);
    }

    /// Rz(psi) Ry(beta) Rx(phi), row-major as MuJoCo's xmat (its columns the body's axes).
    fn rotation(psi: f64, beta: f64, phi: f64) -> [f64; 9] {
        let rz = [[psi.cos(), -psi.sin(), 0.0], [psi.sin(), psi.cos(), 0.0], [0.0, 0.0, 1.0]];
        let ry = [[beta.cos(), 0.0, beta.sin()], [0.0, 1.0, 0.0], [-beta.sin(), 0.0, beta.cos()]];
        let rx = [[1.0, 0.0, 0.0], [0.0, phi.cos(), -phi.sin()], [0.0, phi.sin(), phi.cos()]];
        let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| -> [[f64; 3]; 3] { std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())) };
        let r = mul(mul(rz, ry), rx);
        std::array::from_fn(|k| r[k / 3][k % 3])
    }

    fn dot(a: Vec3, b: Vec3) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() <= tol * (1.0 + b[i].abs()))
    }

    /// The record row `k` of the vehicle's channels.
    fn row(b: &BikeModel, k: usize) -> VehicleRecord {
        let n = VehicleRecord::NAMES.len();
        VehicleRecord::from_array(b.vehicle[k * n..(k + 1) * n].try_into().unwrap())
    }

    fn work(b: &BikeModel, name: &str) -> f64 {
        b.work()[WORK_NAMES.iter().position(|n| *n == name).unwrap()]
    }

    #[test]
    fn a_bad_bike_is_refused_naming_its_key() {
        let key = |cfg: BikeConfig| BikeModel::new(cfg, tire(), tire()).err().map(|e| e.key);
        assert_eq!(key(bike_config()), None);
        type Set = fn(&mut BikeConfig, f64);
        let positive: [(&str, Set); 11] = [
            ("drive.gearbox_sprocket_radius", |c, v| c.drive.gearbox_sprocket_radius = v),
            ("drive.rear_sprocket_radius", |c, v| c.drive.rear_sprocket_radius = v),
            ("drive.max_wheel_torque", |c, v| c.drive.max_wheel_torque = v),
            ("brakes.max_wheel_torque", |c, v| c.brakes.max_wheel_torque = v),
            ("t_air", |c, v| c.t_air = v),
            ("t_track", |c, v| c.t_track = v),
            ("gravity", |c, v| c.gravity = v),
            ("crash_roll", |c, v| c.crash_roll = v),
            ("max_path_error", |c, v| c.max_path_error = v),
            ("record_interval", |c, v| c.record_interval = v),
            ("aero.air_density", |c, v| c.aero.air_density = v),
        ];
        for (name, set) in positive {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let mut c = bike_config();
                set(&mut c, bad);
                assert_eq!(key(c), Some(format!("bike.{name}")), "{name} = {bad}");
            }
        }
        let upper = |stiffness: f64, damping: f64| {
            let mut c = bike_config();
            c.upper_body = Some(UpperBodyConfig { dof: 11, qpos: 11, stiffness, damping });
            key(c)
        };
        assert_eq!(upper(300.0, 0.0), None);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(upper(bad, 10.0), Some("bike.upper_body.stiffness".into()), "{bad}");
        }
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(upper(300.0, bad), Some("bike.upper_body.damping".into()), "{bad}");
        }
        let share = |front_share: f64| {
            let mut c = bike_config();
            c.brakes.front_share = front_share;
            key(c)
        };
        assert_eq!((share(0.0), share(1.0)), (None, None));
        for bad in [-0.01, 1.01, f64::NAN] {
            assert_eq!(share(bad), Some("bike.brakes.front_share".into()), "{bad}");
        }
        for g in [[0.2, 0.01, 0.0], [f64::NAN, 0.0, 0.0], [0.2, 0.0, f64::INFINITY]] {
            let mut c = bike_config();
            c.drive.gearbox_sprocket_centre = g;
            assert_eq!(key(c), Some("bike.drive.gearbox_sprocket_centre".into()), "{g:?}");
        }
        let mut c = bike_config();
        c.road_grip = 0.0;
        assert_eq!(key(c), Some("bike.road_grip".into()));
        let mut c = bike_config();
        c.front.crown_radius = R0;
        assert_eq!(key(c), Some("bike.front.crown_radius".into()));
        let mut c = bike_config();
        c.rear.unloaded_radius = -1.0;
        assert_eq!(key(c), Some("bike.rear.unloaded_radius".into()));
        let mut c = bike_config();
        c.path.ds = 0.0;
        assert_eq!(key(c), Some("rider.path.ds".into()));
        // A brush without a Magic Formula has no load law and no rolling radius.
        let brush = |mf: bool| {
            use crate::tire::testing::{brush_params, config, mf_params, thermal};
            let m = crate::tire::MechanicsConfig::Brush { params: brush_params(3.6e7, 3.6e7, 3.6e4), magic_formula: mf.then(|| Box::new(mf_params())) };
            TireComponent::new(thermal(0.1), config(m, true)).unwrap()
        };
        assert_eq!(BikeModel::new(bike_config(), brush(false), tire()).err().map(|e| e.key), Some("bike.front".into()));
        assert_eq!(BikeModel::new(bike_config(), tire(), brush(false)).err().map(|e| e.key), Some("bike.rear".into()));
        // With one, it rides, but is not linearized; nor is a state that is not finite.
        let b = BikeModel::new(bike_config(), brush(true), brush(true)).unwrap();
        let a = states([V / 0.31; 2], 0.0);
        let mut xfrc = vec![0.0; 24];
        let e = b.forces_at_contact_slips(&body_states(&a), [[0.0; 2]; 2], 0.0, &mut xfrc).err().unwrap();
        assert!(e.message.contains("only a Magic Formula tire"), "{e}");
        let b = bike();
        assert!(b.forces_at_contact_slips(&body_states(&a), [[0.0, f64::NAN], [0.0; 2]], 0.0, &mut xfrc).is_err());
        assert!(b.forces_at_contact_slips(&body_states(&a), [[0.0; 2]; 2], f64::INFINITY, &mut xfrc).is_err());
        let mut bad = a.clone();
        bad[4][3] = f64::NAN;
        assert!(b.forces_at_contact_slips(&body_states(&bad), [[0.0; 2]; 2], 0.0, &mut xfrc).is_err());
        let mut bad = a.clone();
        bad[0][4] = f64::INFINITY;
        assert!(b.forces_at_contact_slips(&body_states(&bad), [[0.0; 2]; 2], 0.0, &mut xfrc).is_err());
    }

    #[test]
    fn the_model_reports_its_extent_path_and_tires() {
        let b = bike();
        assert_eq!(b.extent(), (4, 11, 10));
        let mut c = bike_config();
        c.upper_body = Some(UpperBodyConfig { dof: 11, qpos: 12, stiffness: 300.0, damping: 20.0 });
        c.rear_frame_body = 5;
        assert_eq!(bike_with(c).extent(), (6, 12, 13));
        assert!((b.path_length() - 200.0).abs() < 1e-12);
        assert_eq!((b.time(), b.station(), b.finished()), (0.0, 0.0, false));
        assert!(std::ptr::eq(b.tire(false), &b.front.tire) && std::ptr::eq(b.tire(true), &b.rear.tire));
    }

    /// The ledger books each source's power (a wrench's F.v + T.w at the
    /// body's centre of mass, a torque's q qdot, a damper's -c qdot^2) over
    /// each step by the trapezoidal rule, by hand.
    #[test]
    fn the_ledger_books_each_power_over_the_step_by_the_trapezoidal_rule() {
        // Body 1 with its centre of mass at the root's: its cvel is its own.
        let xpos = [0.0, 0.0, 0.0, 1.0, 2.0, 3.0];
        let eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let xmat: Vec<f64> = eye.iter().chain(&eye).copied().collect();
        let (cvel0, qvel0) = ([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.2, -0.3, 1.0, -2.0, 0.5], [0.0, 4.0, -2.0]);
        let (cvel1, qvel1) = ([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.4, 0.1, 3.0, 0.0, -1.0], [0.0, 2.0, 3.0]);
        let s0 = BodyStates { xpos: &xpos, xipos: &xpos, xmat: &xmat, cvel: &cvel0, root_com: [1.0, 2.0, 3.0], qvel: &qvel0 };
        let s1 = BodyStates { cvel: &cvel1, qvel: &qvel1, ..s0 };
        let mut ledger = Ledger::default();
        ledger.wrenches[0] = Wrench { body: 1, force: [10.0, 20.0, -5.0], torque: [1.0, -2.0, 3.0] };
        ledger.torques[0] = (1, 3.0);
        ledger.dampers[0] = (2, 5.0);
        // F.v + T.w: 10 - 40 - 2.5 + 0.1 - 0.4 - 0.9; then 30 + 5 - 0.8 + 0.3.
        let (p0, p1) = ([-33.7, 12.0, -20.0], [34.5, 6.0, -45.0]);
        let at = |p: [f64; N_SOURCES]| [p[0], p[N_WRENCH], p[N_WRENCH + N_TORQUE]];
        let (q0, q1) = (ledger.powers(&s0), ledger.powers(&s1));
        for i in 0..3 {
            assert!((at(q0)[i] - p0[i]).abs() < 1e-12 && (at(q1)[i] - p1[i]).abs() < 1e-12, "{q0:?} {q1:?}");
        }
        assert_eq!(q0.iter().filter(|p| **p != 0.0).count(), 3);
        ledger.open(&s0, 0.01);
        ledger.close(&s1);
        ledger.open(&s1, 0.02);
        ledger.close(&s0);
        let expected: [f64; 3] = std::array::from_fn(|i| 0.5 * (p0[i] + p1[i]) * (0.01 + 0.02));
        for i in 0..3 {
            assert!((at(ledger.work)[i] - expected[i]).abs() < 1e-12, "{:?} {expected:?}", at(ledger.work));
        }
    }

    /// Heading, roll and pitch from the frame's axes (a frame headed 0.3
    /// rad, pitched nose up by 0.1 rad and rolled right by 0.2 rad about its
    /// own forward axis: roll asin(cos(0.1) sin(0.2))), the speed as the
    /// rear wheel centre's along the heading, the roll rate as the frame's
    /// about its forward axis.
    #[test]
    fn the_rider_senses_the_frame_s_attitude_and_the_rear_wheel_s_speed() {
        // The frame as body 2 and the front wheel as body 1, the rear wheel
        // (body 3) at (-0.65, 0.15, h) turning at w_r.
        let mut c = bike_config();
        (c.rear_frame_body, c.front.body) = (2, 1);
        let mut b = bike_with(c);
        let mut a = states([60.0, 60.0], 0.0);
        let m = rotation(0.3, -0.1, 0.2);
        a[2][18..27].copy_from_slice(&m);
        a[3][12..15].copy_from_slice(&[0.2, -0.1, 0.4]);
        let h = R0 - 0.006;
        a[0][6..9].copy_from_slice(&[0.0, 0.0, 0.5]);
        (a[0][10], a[1][10]) = (0.15, 0.15);
        let w_r = [0.2, 0.3, -0.1];
        a[3][18..24].copy_from_slice(&[w_r[0], w_r[1], w_r[2], 12.0, 5.0, 1.0]);
        a[4][6] = 0.7;
        let s = body_states(&a);
        let (sensed, pitch) = b.sensed(&s);
        assert!((sensed.heading - 0.3).abs() < 1e-14 && (pitch - 0.1).abs() < 1e-14, "{} {pitch}", sensed.heading);
        assert!((sensed.roll - (0.1_f64.cos() * 0.2_f64.sin()).asin()).abs() < 1e-14, "{}", sensed.roll);
        assert_eq!((sensed.x, sensed.y), (-0.65, 0.15));
        // The rear wheel centre's velocity: cvel's v (at the root's centre of
        // mass, (0, 0, 0.5)) plus w_r x (its offset from there).
        let wr = cross(w_r, [-0.65, 0.15, h - 0.5]);
        let v: Vec3 = std::array::from_fn(|i| [12.0, 5.0, 1.0][i] + wr[i]);
        assert!((sensed.speed - (v[0] * 0.3_f64.cos() + v[1] * 0.3_f64.sin())).abs() < 1e-14, "{}", sensed.speed);
        // The frame's forward axis: (cos(beta) cos(psi), cos(beta) sin(psi), -sin(beta)).
        let forward = [0.1_f64.cos() * 0.3_f64.cos(), 0.1_f64.cos() * 0.3_f64.sin(), 0.1_f64.sin()];
        assert!((m[0] - forward[0]).abs() < 1e-15 && (m[3] - forward[1]).abs() < 1e-15 && (m[6] - forward[2]).abs() < 1e-15);
        assert!((sensed.roll_rate - dot([0.2, -0.1, 0.4], forward)).abs() < 1e-15, "{}", sensed.roll_rate);
        assert_eq!(sensed.steer_rate, 0.7);
        assert_eq!(sensed.grip, b.front.tire.output().state.grip);
        // The record: the same velocity in the world, the frame's yaw rate.
        let mut qpos = [0.0; 12];
        (qpos[7], qpos[8], qpos[9]) = (0.01, 0.02, 0.03);
        b.record(&s, &qpos, &sensed);
        let r = row(&b, 0);
        assert!(close([r.vx_world, r.vy_world, r.vz_world], v, 1e-15), "{:?} {v:?}", [r.vx_world, r.vy_world, r.vz_world]);
        assert_eq!((r.yaw_rate, r.x, r.y, r.heading, r.roll, r.speed), (0.4, -0.65, 0.15, sensed.heading, sensed.roll, sensed.speed));
        assert_eq!((r.roll_rate, r.steer, r.fork_travel, r.swingarm_angle), (sensed.roll_rate, 0.01, 0.02, 0.03));
    }

    /// Drag -1/2 rho CdA |v| v and lift 1/2 rho ClA |v|^2 (up) at the
    /// centre of pressure, with v that point's velocity; the torque about
    /// the frame's centre of mass.
    #[test]
    fn aero_drags_against_the_air_speed_and_lifts_at_the_centre_of_pressure() {
        // The frame as body 2, its origin at (1.2, -0.7, 0.5), its centre of
        // mass at (1.3, -0.7, 0.4); the front wheel as body 1.
        let mut c = bike_config();
        c.aero = AeroConfig { drag_area: 0.3, lift_area: 0.05, air_density: 1.2, centre_of_pressure: [0.2, 0.1, 0.6] };
        (c.rear_frame_body, c.front.body) = (2, 1);
        let b = bike_with(c);
        let mut a = states([60.0, 60.0], 0.0);
        let m = rotation(0.5, 0.2, -0.3);
        let (origin, com) = ([1.2, -0.7, 0.5], [1.3, -0.7, 0.4]);
        a[0][6..9].copy_from_slice(&origin);
        a[1][6..9].copy_from_slice(&com);
        a[2][18..27].copy_from_slice(&m);
        a[3][12..18].copy_from_slice(&[0.1, -0.2, 0.3, 20.0, 1.0, -0.5]);
        let w = b.aero(&body_states(&a));
        // The centre of pressure: the frame's origin plus R c.
        let c = [0.2, 0.1, 0.6];
        let p: Vec3 = std::array::from_fn(|i| origin[i] + (0..3).map(|j| m[3 * i + j] * c[j]).sum::<f64>());
        // Its velocity: the frame's at the root's centre of mass (0, 0, 0.5), plus w x r.
        let v: Vec3 = std::array::from_fn(|i| [20.0, 1.0, -0.5][i] + cross([0.1, -0.2, 0.3], [p[0], p[1], p[2] - 0.5])[i]);
        let speed = dot(v, v).sqrt();
        let f: Vec3 = std::array::from_fn(|i| -0.5 * 1.2 * 0.3 * speed * v[i] + if i == 2 { 0.5 * 1.2 * 0.05 * speed * speed } else { 0.0 });
        assert_eq!(w.body, 2);
        assert!(close(w.force, f, 1e-14), "{:?} {f:?}", w.force);
        assert!(close(w.torque, cross(std::array::from_fn(|i| p[i] - com[i]), f), 1e-13), "{:?}", w.torque);
    }

    /// Fx at the slip point (Re from the axle along the radial direction,
    /// with the contact's offset across it), Fy and Fz at the contact, Mz
    /// about the road normal and Mx, My about the contact frame's axes; on a
    /// leaning, yawed wheel whose centre of mass is off its centre.
    #[test]
    fn tire_wrenches_put_fx_at_the_slip_point_and_the_moments_in_the_contact_frame() {
        let b = bike();
        let mut a = states([60.0, 60.0], 0.0);
        a[2][18..27].copy_from_slice(&rotation(0.3, 0.0, 0.4));
        let com = [0.66, -0.005, R0 - 0.004];
        a[1][6..9].copy_from_slice(&com);
        let s = body_states(&a);
        let pose = s.wheel(b.front.wheel.link);
        let c = contact(&b.front.wheel.geometry, &pose, &Road::default()).unwrap();
        let on = OnRoad { contact: Some(c), centre: pose.centre, fz: 900.0, rolling_radius: 0.305, state: b.front.state };
        let o = TireForces { fx: 300.0, fy: -500.0, mx: 7.0, my: -11.0, mz: 13.0 };
        let [slip, normal, moments] = tire_wrenches(&s, 2, &on, o);
        let rel: Vec3 = std::array::from_fn(|i| c.point[i] - pose.centre[i]);
        let along = dot(rel, c.radial);
        let slip_point: Vec3 = std::array::from_fn(|i| pose.centre[i] + 0.305 * c.radial[i] + rel[i] - along * c.radial[i]);
        let moment = |p: Vec3, f: Vec3| cross(std::array::from_fn(|i| p[i] - com[i]), f);
        let fx: Vec3 = std::array::from_fn(|i| 300.0 * c.x[i]);
        let fy: Vec3 = std::array::from_fn(|i| -500.0 * c.y[i]);
        let fz: Vec3 = std::array::from_fn(|i| 900.0 * c.z[i]);
        let (mfx, mfy) = (moment(slip_point, fx), moment(c.point, fy));
        assert!(close(slip.force, std::array::from_fn(|i| fx[i] + fy[i]), 1e-14), "{:?}", slip.force);
        assert!(close(slip.torque, std::array::from_fn(|i| mfx[i] + mfy[i] + 13.0 * c.z[i]), 1e-13), "{:?}", slip.torque);
        assert!(close(normal.force, fz, 1e-14) && close(normal.torque, moment(c.point, fz), 1e-13), "{normal:?}");
        assert_eq!(moments.force, [0.0; 3]);
        assert!(close(moments.torque, std::array::from_fn(|i| 7.0 * c.x[i] - 11.0 * c.y[i]), 1e-14), "{moments:?}");
        assert!([slip, normal, moments].iter().all(|w| w.body == 2));
        // Unloaded or in the air: nothing, on the wheel's body.
        let none = Wrench { body: 2, ..Default::default() };
        assert_eq!(tire_wrenches(&s, 2, &OnRoad { fz: 0.0, ..on }, o), [none; 3]);
        assert_eq!(tire_wrenches(&s, 2, &OnRoad { contact: None, ..on }, o), [none; 3]);
    }

    /// A wheel leaning 0.5 rad on its crown, pressed 5 mm in: its load is
    /// the Magic Formula's at that deflection, camber, speed and spin, and
    /// its slip ratio is at the effective rolling radius less the crown's
    /// rho (1 - cos(gamma)); lifted clear, no load and the last radius kept.
    #[test]
    fn a_leaning_wheel_rolls_at_the_effective_radius_less_the_camber_drop() {
        let b = bike();
        let gamma = 0.5_f64;
        let mut a = states([60.0, 60.0], 0.0);
        a[2][18..27].copy_from_slice(&rotation(0.0, 0.0, gamma));
        a[3][16] += 1.5;
        let h = (R0 - 0.09) * gamma.cos() + 0.09 - 0.005;
        (a[0][8], a[1][8]) = (h, h);
        let on = wheel_on_road(&b.front, &body_states(&a), &Road::default(), (40.0, -30.0)).unwrap();
        let c = on.contact.unwrap();
        assert!((c.deflection - 0.005).abs() < 1e-12 && (c.camber - gamma).abs() < 1e-12, "{c:?}");
        let mf = b.front.tire.mechanics().mf().unwrap();
        let p = b.front.tire.output().state.p_gauge;
        let u = MfInput { fz: 0.0, kappa: 0.0, alpha: 0.0, gamma: c.camber, vx: c.vx, pressure: p, omega: Some(c.spin) };
        let fz = mf.normal_load(&u, c.deflection, c.rate, 40.0, -30.0);
        assert!(fz > 500.0 && on.fz == fz && on.state.fz == fz, "{fz} {}", on.fz);
        let re = mf.effective_radius(fz, p, c.spin) - 0.09 * (1.0 - c.camber.cos());
        assert!((on.rolling_radius - re).abs() < 1e-15, "{} {re}", on.rolling_radius);
        assert!((on.state.slip_ratio - (60.0 * re - c.vx) / c.vx.abs()).abs() < 1e-13, "{}", on.state.slip_ratio);
        assert!(c.slip_angle() > 0.05, "sliding to the left: {}", c.slip_angle());
        assert_eq!((on.state.slip_angle, on.state.camber, on.state.vx), (c.slip_angle(), c.camber, c.vx));
        assert_eq!((on.state.t_air, on.state.t_track), (298.15, 308.15));
        assert_eq!(on.centre, [0.65, 0.0, h]);
        // Lifted 10 cm: the contact is there (a gap), but no load.
        (a[0][8], a[1][8]) = (h + 0.1, h + 0.1);
        let lifted = wheel_on_road(&b.front, &body_states(&a), &Road::default(), (0.0, 0.0)).unwrap();
        assert!(lifted.contact.is_some_and(|c| c.deflection < 0.0) && lifted.fz == 0.0);
        // Lying flat: no contact, no load, the last radius.
        let mut b = b;
        b.front.rolling_radius = 0.301;
        b.front.state.fz = 800.0;
        a[2][18..27].copy_from_slice(&rotation(0.0, 0.0, std::f64::consts::FRAC_PI_2));
        let flat = wheel_on_road(&b.front, &body_states(&a), &Road::default(), (0.0, 0.0)).unwrap();
        assert!(flat.contact.is_none() && flat.fz == 0.0 && flat.state.fz == 0.0 && flat.rolling_radius == 0.301);
        assert_eq!(flat.state.t_track, 308.15);
    }

    /// One step's forces, on a bike braking (5 m/s over the path's speed):
    /// the rows and entries it owns overwritten, the rest left; the brakes
    /// split 70/30 once the wheels carry load; the record every 10 ms.
    #[test]
    fn a_step_writes_what_it_owns_and_books_the_work_of_each_torque() {
        let mut c = bike_config();
        c.gains.steer_rate = 10.0;
        c.gains.speed = 50.0;
        c.path.speed = vec![15.0; 2001];
        c.fork_damping = 100.0;
        c.swingarm_damping = 30.0;
        let mut b = bike_with(c);
        let mut a = states([V / 0.31 * 1.002, V / 0.31 * 1.01], 0.0);
        (a[4][6], a[4][7], a[4][8]) = (0.5, 0.2, -0.1);
        a[3][8] = 0.05;
        let s = body_states(&a);
        let mut qpos = [0.0; 12];
        (qpos[7], qpos[8], qpos[9]) = (0.01, 0.02, 0.03);
        let (mut qfrc, mut xfrc) = (vec![3.0; 12], vec![7.0; 24]);
        let (n, dt) = (25, 1e-3);
        let start = std::time::Instant::now();
        for _ in 0..n {
            assert!(b.step(&s, &qpos, &mut qfrc, &mut xfrc, dt).unwrap().is_none());
        }
        let wall = start.elapsed().as_secs_f64();
        assert!((b.time() - n as f64 * dt).abs() < 1e-15);
        // Not its own: the world's row, the free joint's, fork's and swingarm's and dof 11.
        assert_eq!(&xfrc[..6], &[7.0; 6]);
        assert!([0, 1, 2, 3, 4, 5, 7, 8, 11].iter().all(|&d| qfrc[d] == 3.0), "{qfrc:?}");
        // Steering: the arms' damping of the steer rate (the welded rider adds nothing).
        assert_eq!(qfrc[6], -10.0 * 0.5);
        // Braking by 50 N m s/m times 5 m/s: 70 % at the front, 30 % at the rear, against the spin.
        assert!((qfrc[9] + 175.0).abs() < 1e-9 && (qfrc[10] + 75.0).abs() < 1e-9, "{:?}", &qfrc[9..]);
        // The frame, the wheels: the sum of their wrenches (no drive while braking).
        let l = &b.ledger;
        let aero = b.aero(&s);
        assert_eq!(l.wrenches[8], aero);
        assert_eq!((l.wrenches[6].force, l.wrenches[7].force), ([0.0; 3], [0.0; 3]));
        for (body, sources) in [(1, 7..9), (2, 0..3), (3, 3..7)] {
            let mut expected = [0.0; 6];
            for w in &l.wrenches[sources] {
                assert_eq!(w.body, body);
                for i in 0..3 {
                    expected[i] += w.force[i];
                    expected[3 + i] += w.torque[i];
                }
            }
            assert_eq!(&xfrc[6 * body..6 * body + 6], &expected, "body {body}");
        }
        assert!(xfrc[14] > 500.0 && xfrc[20] > 500.0, "both wheels loaded: {xfrc:?}");
        // The work of each torque and damper: steady powers over the 24 closed
        // steps (the first step's brakes were off: the wheels had no load yet).
        let closed = (n - 1) as f64 * dt;
        assert!((work(&b, "steering") - closed * -5.0 * 0.5).abs() < 1e-12);
        assert!((work(&b, "brake_front") - (closed - dt) * -175.0 * a[4][9]).abs() < 1e-9, "{}", work(&b, "brake_front"));
        assert!((work(&b, "brake_rear") - (closed - dt) * -75.0 * a[4][10]).abs() < 1e-9);
        assert!((work(&b, "suspension_front") - closed * -100.0 * 0.04).abs() < 1e-12);
        assert!((work(&b, "suspension_rear") - closed * -30.0 * 0.01).abs() < 1e-12);
        // The drag at the frame's origin, moving at V: -1/2 rho CdA V^3.
        assert!((aero.power(&s) + 0.5 * 1.225 * 0.3 * V.powi(3)).abs() < 1e-9, "{}", aero.power(&s));
        assert!((work(&b, "aero") - closed * aero.power(&s)).abs() < 1e-9);
        assert_eq!((work(&b, "drive_wheel"), work(&b, "body_lean"), work(&b, "body_lean_damping")), (0.0, 0.0, 0.0));
        // Recorded at the first step, then every 10 ms.
        let rows = b.vehicle.len() / VehicleRecord::NAMES.len();
        assert_eq!((rows, b.vehicle.len() % VehicleRecord::NAMES.len()), (3, 0));
        for (k, t) in [0.001, 0.01, 0.02].into_iter().enumerate() {
            assert!((row(&b, k).t - t).abs() < 1e-12, "row {k}: {}", row(&b, k).t);
        }
        let r = row(&b, 2);
        assert_eq!((r.x, r.y, r.heading, r.station, r.lateral_error, r.target_roll), (-0.65, 0.0, 0.0, 0.0, 0.0, 0.0));
        assert!((r.speed - V).abs() < 1e-12 && (r.vx_world - V).abs() < 1e-12 && r.vy_world == 0.0 && r.vz_world == 0.0);
        assert_eq!((r.steer, r.fork_travel, r.swingarm_angle, r.body_lean), (0.01, 0.02, 0.03, 0.0));
        assert_eq!((r.steer_rate, r.steer_torque, r.yaw_rate, r.roll_rate), (0.5, -5.0, 0.05, 0.0));
        assert_eq!((r.target_speed, r.drive_torque), (15.0, 0.0));
        assert!((r.brake_torque_front - 175.0).abs() < 1e-9 && (r.brake_torque_rear - 75.0).abs() < 1e-9);
        assert_eq!((r.com_x, r.com_y, r.com_z), (0.0, 0.0, 0.5));
        // The tires' rows: the wheel state (front and rear apart) and the tire's output.
        for (i, w) in [&b.front, &b.rear].into_iter().enumerate() {
            assert_eq!(b.tires[i].len(), 3 * BikeModel::TIRE_CHANNELS);
            let last = &b.tires[i][2 * BikeModel::TIRE_CHANNELS..];
            assert!((last[2] - w.state.slip_ratio).abs() < 1e-6 && last[6] == 308.15, "{:?}", &last[..N_WHEEL]);
            assert!(last[N_WHEEL..].iter().all(|v| v.is_finite()));
        }
        assert!(b.tires[1][2 * BikeModel::TIRE_CHANNELS + 2] > b.tires[0][2 * BikeModel::TIRE_CHANNELS + 2] + 5e-3);
        assert!(b.timing().iter().all(|t| *t > 0.0) && b.timing().iter().sum::<f64>() <= wall, "{:?} in {wall} s", b.timing());
        // A state that diverged ends the ride, which then stays ended.
        let mut bad = a.clone();
        bad[4][0] = f64::NAN;
        let reason = b.step(&body_states(&bad), &qpos, &mut qfrc, &mut xfrc, dt).unwrap().unwrap().reason.clone();
        assert!(reason.contains("diverged"), "{reason}");
        assert_eq!(b.crash().map(|c| c.reason.as_str()), Some(reason.as_str()));
        let (t, before) = (b.time(), xfrc.clone());
        assert!(b.step(&s, &qpos, &mut qfrc, &mut xfrc, dt).unwrap().is_some_and(|c| c.t == t));
        assert_eq!((b.time(), &xfrc), (t, &before));
    }

    /// The rider eases the drive as the front goes light and the brakes as
    /// the rear does, in proportion below 150 N; the drive is capped at its
    /// limit, and the chain pulls the rear wheel and the frame.
    #[test]
    fn a_light_wheel_eases_the_drive_or_the_brakes_and_the_drive_is_capped() {
        let ride = |path_speed: f64, front_lift: f64, rear_lift: f64| {
            let mut c = bike_config();
            c.gains.speed = 50.0;
            c.path.speed = vec![path_speed; 2001];
            let mut b = bike_with(c);
            let mut a = states([V / 0.31; 2], rear_lift);
            (a[0][8], a[1][8]) = (a[0][8] + front_lift, a[1][8] + front_lift);
            let s = body_states(&a);
            let (mut qfrc, mut xfrc) = (vec![0.0; 12], vec![0.0; 24]);
            for _ in 0..3 {
                b.step(&s, &[0.0; 12], &mut qfrc, &mut xfrc, 1e-3).unwrap();
            }
            let fz = (b.front.state.fz, b.rear.state.fz);
            let r = row(&b, 0);
            b.step(&s, &[0.0; 12], &mut qfrc, &mut xfrc, 1e-3).unwrap();
            (b, a, fz, xfrc, r)
        };
        // 5 m/s slow, the front 0.4 mm in: 250 N m asked, eased by Fz / 150.
        let (b, _, (ff, fr), _, _) = ride(25.0, 0.0056, 0.0);
        assert!(ff > 10.0 && ff < 140.0 && fr > 500.0, "{ff} {fr}");
        assert!((b.drive_torque - 250.0 * ff / 150.0).abs() < 1e-9, "{}", b.drive_torque);
        assert_eq!((b.front.brake, b.rear.brake), (0.0, 0.0));
        // 5 m/s fast, the rear light: the brake eased by its Fz / 150, and
        // the rear's share at most its share of the load.
        let (b, _, (ff, fr), _, _) = ride(15.0, 0.0, 0.0056);
        assert!(fr > 10.0 && fr < 140.0 && ff > 500.0, "{ff} {fr}");
        let brake = 250.0 * fr / 150.0;
        let rear_share = fr / (ff + fr);
        assert!((b.rear.brake - brake * rear_share).abs() < 1e-9 && (b.front.brake - brake * (1.0 - rear_share)).abs() < 1e-9, "{} {}", b.front.brake, b.rear.brake);
        assert_eq!(b.drive_torque, 0.0);
        // 20 m/s slow: 1000 N m asked, 600 given; the first row (the
        // first step, unloaded) drove nothing.
        let (b, a, _, xfrc, first) = ride(40.0, 0.0, 0.0);
        assert_eq!((b.drive_torque, first.drive_torque), (600.0, 0.0));
        let s = body_states(&a);
        let [wheel, frame] = chain_pull(&s, 3, 1, &b.cfg.drive, 600.0);
        assert_eq!((b.ledger.wrenches[6], b.ledger.wrenches[7]), (wheel, frame));
        let rear: Vec<f64> = (0..6).map(|i| b.ledger.wrenches[3..7].iter().map(|w| if i < 3 { w.force[i] } else { w.torque[i - 3] }).sum()).collect();
        assert!((0..6).all(|i| (xfrc[18 + i] - rear[i]).abs() < 1e-9), "{:?} {rear:?}", &xfrc[18..]);
        assert!(wheel.force[0] > 5000.0 && (xfrc[6] - frame.force[0] - b.ledger.wrenches[8].force[0]).abs() < 1e-9);
    }

    /// A rider hanging off: the trunk's muscles add k theta* to the hinge
    /// (the spring and damper are MuJoCo's), the record has the torque
    /// holding the body, -k (theta - theta*) - c theta'.
    #[test]
    fn the_upper_body_leans_into_the_turn_held_by_the_trunk() {
        let mut c = bike_config();
        c.upper_body = Some(UpperBodyConfig { dof: 11, qpos: 11, stiffness: 300.0, damping: 20.0 });
        c.gains.body_lean = 0.5;
        c.gains.steer_rate = 10.0;
        c.path.y = vec![1.0; 2001];
        let mut b = bike_with(c);
        let mut a = states([V / 0.31; 2], 0.0);
        (a[4][6], a[4][11]) = (0.5, 0.3);
        let s = body_states(&a);
        let mut qpos = [0.0; 12];
        qpos[11] = 0.05;
        let (mut qfrc, mut xfrc) = (vec![3.0; 12], vec![0.0; 24]);
        for _ in 0..11 {
            b.step(&s, &qpos, &mut qfrc, &mut xfrc, 1e-3).unwrap();
        }
        // The path 1 m to the left, 20 m ahead of the nearest sample (0, 1):
        // from the rear wheel at (-0.65, 0) the point (20, 1).
        let k = 2.0 * 1.0 / (20.65_f64.powi(2) + 1.0);
        let lean = 0.5 * -(V * V * k / 9.81).atan();
        let r = row(&b, 1);
        assert!((r.target_body_lean - lean).abs() < 1e-12 && lean < -0.05, "{} {lean}", r.target_body_lean);
        assert!((qfrc[11] - 300.0 * lean).abs() < 1e-9, "{}", qfrc[11]);
        assert_eq!(qfrc[6], -5.0);
        assert!((r.body_lean_torque - (-300.0 * (0.05 - lean) - 20.0 * 0.3)).abs() < 1e-9, "{}", r.body_lean_torque);
        assert_eq!(r.body_lean, 0.05);
        let closed = 10.0 * 1e-3;
        assert!((work(&b, "body_lean") - closed * 300.0 * lean * 0.3).abs() < 1e-12);
        assert!((work(&b, "body_lean_damping") - closed * -20.0 * 0.09).abs() < 1e-12);
    }

    /// Each way a ride ends, with the fall's cause: a tire saturated (slip
    /// angle beyond 0.2 rad or slip ratio beyond 0.3, loaded) up to a second
    /// before it.
    #[test]
    fn a_fall_is_named_for_the_tire_that_saturated_within_the_last_second() {
        let mut b = bike();
        let a = states([V / 0.31; 2], 0.0);
        let on = wheel_on_road(&b.front, &body_states(&a), &Road::default(), (0.0, 0.0)).unwrap().contact;
        let on = [on, on];
        let upright = Sensed { x: 0.0, y: 0.0, heading: 0.0, speed: 20.0, roll: 0.0, roll_rate: 0.0, steer_rate: 0.0, grip: 1.0 };
        let rolled = |roll: f64| Sensed { roll, ..upright };
        let fall = |b: &mut BikeModel, sensed: Sensed, contacts: &[Option<Contact>; 2]| {
            b.crash = None;
            b.check_crash(&sensed, contacts);
            b.crash.as_ref().map(|c| (c.t, c.reason.clone()))
        };
        let reason = |b: &mut BikeModel, sensed: Sensed| fall(b, sensed, &on).map(|c| c.1);
        b.time = 3.0;
        assert_eq!(reason(&mut b, upright), None);
        assert_eq!(reason(&mut b, rolled(1.2)), None, "at crash_roll itself");
        assert_eq!(fall(&mut b, rolled(1.3), &on), Some((3.0, "fell over at 74 deg of roll: lost balance (capsize)".into())));
        assert_eq!(reason(&mut b, rolled(-1.3)), Some("fell over at -74 deg of roll: lost balance (capsize)".into()));
        // The front slides at 3 s: a fall up to a second later is its fault.
        b.front.state = WheelState { fz: 800.0, slip_angle: -0.21, ..b.front.state };
        assert_eq!(reason(&mut b, upright), None);
        assert_eq!(b.front.saturated_at, 3.0);
        b.front.state.slip_angle = 0.05;
        b.time = 4.0;
        assert_eq!(reason(&mut b, rolled(1.3)), Some("fell over at 74 deg of roll: front tire saturated".into()));
        b.time = 4.0 + 1e-9;
        assert_eq!(reason(&mut b, rolled(1.3)), Some("fell over at 74 deg of roll: lost balance (capsize)".into()));
        // The rear spinning up; then both.
        b.rear.state = WheelState { fz: 800.0, slip_ratio: 0.31, ..b.rear.state };
        b.time = 5.0;
        assert_eq!(reason(&mut b, rolled(1.3)), Some("fell over at 74 deg of roll: rear tire saturated".into()));
        b.front.state.slip_ratio = -0.35;
        assert_eq!(reason(&mut b, rolled(1.3)), Some("fell over at 74 deg of roll: both tires saturated".into()));
        // Unloaded, any slip; loaded, at the thresholds: not saturated.
        b.time = 10.0;
        b.front.state = WheelState { fz: 0.0, slip_angle: 0.5, slip_ratio: 0.5, ..b.front.state };
        b.rear.state = WheelState { fz: 800.0, slip_angle: -0.2, slip_ratio: -0.3, ..b.rear.state };
        assert_eq!(reason(&mut b, rolled(1.3)), Some("fell over at 74 deg of roll: lost balance (capsize)".into()));
        assert_eq!((b.front.saturated_at, b.rear.saturated_at), (5.0, 5.0));
        // A wheel lying flat is a fall at any roll.
        assert_eq!(fall(&mut b, upright, &[on[0], None]).map(|c| c.1), Some("fell over at 0 deg of roll: lost balance (capsize)".into()));
        assert_eq!(fall(&mut b, upright, &[None, on[1]]).map(|c| c.1), Some("fell over at 0 deg of roll: lost balance (capsize)".into()));
        // Flipped over, either way; a fall is named first.
        b.pitch = 0.8;
        assert_eq!(reason(&mut b, upright), None);
        b.pitch = 0.81;
        assert_eq!(reason(&mut b, upright), Some("flipped over at 46 deg of pitch".into()));
        assert!(reason(&mut b, rolled(1.3)).is_some_and(|r| r.starts_with("fell over")));
        b.pitch = -0.81;
        assert_eq!(reason(&mut b, upright), Some("flipped over at -46 deg of pitch".into()));
        b.pitch = 0.0;
        // Off the path beyond max_path_error (5 m), either side.
        b.commands.lateral_error = 5.0;
        assert_eq!(reason(&mut b, upright), None);
        b.commands.lateral_error = -5.5;
        assert_eq!(reason(&mut b, upright), Some("left the path by 5.5 m".into()));
        b.commands.lateral_error = 0.0;
        assert_eq!(reason(&mut b, Sensed { speed: f64::NAN, ..upright }), Some("the state is no longer finite".into()));
    }

    #[test]
    fn a_brake_share_of_0_or_1_puts_the_whole_brake_at_one_end_as_the_loads_allow() {
        let rear_only = BrakesConfig { front_share: 0.0, max_wheel_torque: 800.0 };
        // All at the rear while it carries everything; the front takes what the rear's load share leaves.
        let rear = BrakeSplit::new(&rear_only, 0.0, 1000.0);
        assert_eq!((rear.torques(500.0), rear.torques(5000.0), rear.largest()), ((0.0, 500.0), (0.0, 800.0), 800.0));
        let even = BrakeSplit::new(&rear_only, 1000.0, 1000.0);
        assert_eq!((even.torques(500.0), even.largest()), ((250.0, 250.0), 1600.0));
        let front_only = BrakesConfig { front_share: 1.0, max_wheel_torque: 800.0 };
        let split = BrakeSplit::new(&front_only, 1000.0, 1000.0);
        assert_eq!((split.torques(1000.0), split.largest()), ((800.0, 0.0), 800.0));
        // Negative loads (a wheel pulled off the road) count as none.
        assert_eq!(BrakeSplit::new(&BrakesConfig { front_share: 0.7, max_wheel_torque: 800.0 }, 1000.0, -50.0).torques(100.0), (100.0, 0.0));
    }

    /// The chain on a frame moved and turned (yawed, pitched, rolled): in the
    /// frame's plane, the pull is tangent to both sprockets over their tops
    /// (each centre its radius from the line, on the same side), the wheel's
    /// torque about its axle is the drive torque about the frame's left
    /// axis, the frame's the opposite force.
    #[test]
    fn the_chain_pulls_tangent_to_both_sprockets_on_a_frame_in_any_pose() {
        let m = rotation(0.4, -0.05, 0.15);
        let fp = [1.0, 2.0, 0.45];
        let world = |p: Vec3| -> Vec3 { std::array::from_fn(|i| fp[i] + (0..3).map(|j| m[3 * i + j] * p[j]).sum::<f64>()) };
        let axle = world([-0.5, 0.0, -0.1]);
        let gear = world([0.05, 0.0, 0.3]);
        let com = world([0.02, 0.0, 0.05]);
        // The rear wheel is body 1, the frame body 2.
        let xpos = [0.0, 0.0, 0.0, axle[0], axle[1], axle[2], fp[0], fp[1], fp[2]];
        let xipos = [0.0, 0.0, 0.0, axle[0], axle[1], axle[2], com[0], com[1], com[2]];
        let xmat: Vec<f64> = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0].iter().chain(&[0.5; 9]).chain(&m).copied().collect();
        let s = BodyStates { xpos: &xpos, xmat: &xmat, xipos: &xipos, cvel: &[0.0; 18], root_com: [0.0; 3], qvel: &[] };
        let d = DriveConfig { gearbox_sprocket_centre: [0.05, 0.0, 0.3], gearbox_sprocket_radius: 0.04, rear_sprocket_radius: 0.1, max_wheel_torque: 600.0 };
        let [wheel, frame] = chain_pull(&s, 1, 2, &d, 250.0);
        let f = wheel.force;
        let left = [m[1], m[4], m[7]];
        assert!((norm(f) - 2500.0).abs() < 1e-9 && dot(f, left).abs() < 1e-9, "{f:?}");
        // The moment of the pull about a centre is |f| times its distance from the line.
        // (The wrench's torque is about the body's centre of mass `com`.)
        let about = |w: &Wrench, q: Vec3, com: Vec3| -> Vec3 { let r: Vec3 = std::array::from_fn(|i| com[i] - q[i]); std::array::from_fn(|i| w.torque[i] + cross(r, w.force)[i]) };
        let on_wheel = about(&wheel, axle, axle);
        assert!(close(on_wheel, std::array::from_fn(|i| 250.0 * left[i]), 1e-12), "{on_wheel:?}");
        let on_gear = about(&frame, gear, com);
        assert!(close(on_gear, std::array::from_fn(|i| -2500.0 * 0.04 * left[i]), 1e-12), "{on_gear:?}");
        assert_eq!(frame.force, [-f[0], -f[1], -f[2]]);
        assert_eq!((wheel.body, frame.body), (1, 2));
    }

    /// The tire is stepped spinning about the road normal at the wheel's
    /// angular velocity along it (on a road sloping across, the wheel's
    /// carrier rolling and yawing): the same dissipation as the tire stepped
    /// alone with that spin, by hand, and not the same without it.
    #[test]
    fn the_tire_spins_about_the_road_normal_at_the_wheel_s_rate_along_it() {
        let mut b = bike();
        let n = [0.0, -0.05, 1.0];
        let len = dot(n, n).sqrt();
        b.road = Road { height: 0.0, normal: n.map(|v| v / len) };
        let spin = V / 0.31 * 1.002;
        let mut a = states([spin, V / 0.31], 0.0);
        a[3][12..15].copy_from_slice(&[0.3, spin, 2.0]);
        let s = body_states(&a);
        let normal_spin = (spin * -0.05 + 2.0) / len;
        let (mut alone, mut still) = (tire(), tire());
        let (mut qfrc, mut xfrc) = (vec![0.0; 12], vec![0.0; 24]);
        for _ in 0..30 {
            b.step(&s, &[0.0; 12], &mut qfrc, &mut xfrc, 1e-3).unwrap();
            alone.step_spinning(&b.front.state, Some(normal_spin), 1e-3).unwrap();
            still.step_spinning(&b.front.state, Some(0.0), 1e-3).unwrap();
        }
        assert!(b.front.state.fz > 500.0 && b.front.state.camber.abs() > 0.04, "{:?}", b.front.state);
        assert_eq!(b.front.tire.dissipated_energy(), alone.dissipated_energy());
        assert_ne!(b.front.tire.dissipated_energy(), still.dissipated_energy());
    }

    /// Below 1 rad/s of spin the brakes hold in proportion to it (a
    /// viscous brake near standstill, so that a stopped wheel is not kicked
    /// back and forth); the wheels carry load after the first step.
    #[test]
    fn the_brakes_act_in_proportion_to_a_spin_below_1_rad_per_s() {
        let mut c = bike_config();
        c.gains.speed = 50.0;
        c.path.speed = vec![15.0; 2001];
        let mut b = bike_with(c);
        let a = states([0.5, -0.25], 0.0);
        let (mut qfrc, mut xfrc) = (vec![0.0; 12], vec![0.0; 24]);
        for _ in 0..2 {
            b.step(&body_states(&a), &[0.0; 12], &mut qfrc, &mut xfrc, 1e-3).unwrap();
        }
        assert!((b.front.brake - 175.0).abs() < 1e-9 && (b.rear.brake - 75.0).abs() < 1e-9, "{} {}", b.front.brake, b.rear.brake);
        assert!((qfrc[9] + 175.0 * 0.5).abs() < 1e-9 && (qfrc[10] - 75.0 * 0.25).abs() < 1e-9, "{:?}", &qfrc[9..]);
    }

    /// A record is taken once the time reaches the next record's within
    /// 1e-9 of a step (the round-off of summed steps), not before.
    #[test]
    fn records_fall_due_within_a_billionth_of_a_step() {
        for (interval, times) in [(0.0100005, [0.001, 0.011, 0.021]), (0.01 + 1e-13, [0.001, 0.010, 0.020])] {
            let mut c = bike_config();
            c.record_interval = interval;
            let mut b = bike_with(c);
            let a = states([V / 0.31; 2], 0.0);
            let (mut qfrc, mut xfrc) = (vec![0.0; 12], vec![0.0; 24]);
            for _ in 0..25 {
                b.step(&body_states(&a), &[0.0; 12], &mut qfrc, &mut xfrc, 1e-3).unwrap();
            }
            let t: Vec<f64> = (0..b.vehicle.len() / VehicleRecord::NAMES.len()).map(|k| row(&b, k).t).collect();
            assert!(t.len() == 3 && t.iter().zip(times).all(|(t, e)| (t - e).abs() < 1e-12), "interval {interval}: {t:?}");
        }
    }

    /// Along the path: the station of the nearest sample to the rear
    /// wheel, and the ride finished once the preview (V times 1 s) reaches
    /// the path's end.
    #[test]
    fn the_station_and_the_finish_follow_the_rider() {
        let mut c = bike_config();
        c.path.x = (0..2001).map(|i| -195.02 + 0.1 * i as f64).collect();
        let mut b = bike_with(c);
        let a = states([V / 0.31; 2], 0.0);
        let (mut qfrc, mut xfrc) = (vec![0.0; 12], vec![0.0; 24]);
        b.step(&body_states(&a), &[0.0; 12], &mut qfrc, &mut xfrc, 1e-3).unwrap();
        assert!((b.station() - 194.4).abs() < 1e-9 && b.finished(), "{} {}", b.station(), b.finished());
        assert!(b.crash().is_none());
    }

    /// A tire without longitudinal slip stiffness (PKX1 = 0: a set with
    /// lateral data only) has no longitudinal relaxation length: its contact
    /// slip ratio does not relax (rate 0), its slip angle does.
    #[test]
    fn a_tire_without_slip_stiffness_has_no_longitudinal_relaxation() {
        use crate::tire::testing::{config, mf_params, thermal};
        let mut p = mf_params();
        p.pkx1 = 0.0;
        let tire = || {
            let mechanics = crate::tire::MechanicsConfig::Mf { params: Box::new(p.clone()), limits: true, alpha_star: true, transient: true };
            TireComponent::new(thermal(0.1), config(mechanics, true)).unwrap()
        };
        let b = BikeModel::new(bike_config(), tire(), tire()).unwrap();
        let a = states([V / 0.31 * 1.002; 2], 0.0);
        let mut xfrc = vec![0.0; 24];
        let out = b.forces_at_contact_slips(&body_states(&a), [[0.01, 0.02]; 2], 0.0, &mut xfrc).unwrap();
        assert_eq!((out.rates[0][0], out.rates[1][0]), (0.0, 0.0));
        assert!(out.rates[0][1] < 0.0 && out.rates[1][1] < 0.0 && out.rates.iter().flatten().all(|r| r.is_finite()), "{:?}", out.rates);
    }
}
