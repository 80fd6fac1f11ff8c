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
    /// The gearbox sprocket's centre in the rear frame body's frame, m.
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
        use crate::tire::testing::{config, mf, thermal};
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
        let cfg: BikeConfig = serde_json::from_value(cfg).unwrap();
        let tire = || TireComponent::new(thermal(0.1), config(mf(true), true)).unwrap();
        BikeModel::new(cfg, tire(), tire()).unwrap()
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
        let mut qvel = vec![0.0; 11];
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
        let mut xfrc = vec![0.0; 24];
        let out = b.forces_at_contact_slips(&s, [[0.0; 2]; 2], 0.0, &mut xfrc).unwrap();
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
}
