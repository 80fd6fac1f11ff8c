"""The straight-running motion of a bike, linearized: its eigenvalues.

At a forward speed the bike runs upright and straight, each wheel spinning
so that it rolls without sliding (found by Newton's method on the in-plane
accelerations: height, pitch, spins). The dynamics are differentiated there
by central differences in MuJoCo's tangent space (positions moved through
the free joint's quaternion); the lateral motion (sideways velocity, roll,
yaw, steer and their rates) decouples from the in-plane motion by symmetry.
The sideways velocity is taken relative to the heading, so that the yaw
angle and the sideways position drop out (neither changes any force), and
what is left is the lateral block: roll, steer, sideways velocity, roll
rate, yaw rate, steer rate.

A benchmark bike rolls on the rigid rolling contact (`BENCHMARK_CONTACT`):
its contact modes, which the constraint of Meijaard et al. (2007) does not
have, are faster than `CONTACT_MODE_RATE` and left out; the rest converge
to the constrained bike's eigenvalues as 1/stiffness and 1/creep
(docs/validation.md).

A full bike rolls on its tires (`OnTires`): the state adds each tire's
contact slips (kappa', alpha'), which relax to the wheel's slips at first
order (`|vx| / sigma (slip - slip')`, the relaxation lengths of the Magic
Formula), and the tires' forces are their Magic Formula's at the contact
slips, the load from the tire's radial stiffness. Its straight running is
driven: the drive torque that holds the speed against rolling resistance
and drag is one more unknown. The lateral block adds the rider's upper body
(its lean and lean rate, when the bike has one) and both alpha'. The
rider is left out (free bars, no lean command); the tires' thermal state
is frozen at their initial state (grip and pressure as they start).
"""

from __future__ import annotations

import numpy as np

from dataclasses import dataclass

from .. import contract as core
from ..errors import ParameterError
from ..units import Quantity, si
from .bike import Bike
from .multibody import Multibody

#: The knife-edge wheels' contact for the benchmark: stiff enough that the
#: benchmark eigenvalues are within 5e-5 1/s of the constrained ones (the
#: errors fall as 1/stiffness and 1/creep; a stiffer creep lets the round-off
#: of the sliding velocity, about 1e-15 V, into the differences).
BENCHMARK_CONTACT = core.RigidRolling(stiffness=1e9, damping=0.0, creep=1e8)
#: Eigenvalues faster than this (1/s) belong to the stiff contact.
CONTACT_MODE_RATE = 1e4
#: Central-difference steps: positions (m, rad; well inside the static
#: deflection of the stiff contact, about 3e-7 m, so that no wheel lifts off)
#: and velocities (m/s, rad/s; the forces are linear in them and the
#: inertial terms quadratic, which central differences take exactly, so a
#: large step keeps the round-off of the creep forces out).
POSITION_STEP = 1e-7
VELOCITY_STEP = 1e-4


def straight_running(mb: Multibody, speed: float, stiffness: float) -> tuple[np.ndarray, np.ndarray]:
    """qpos and qvel of upright, straight running at `speed` (m/s): the
    height, pitch and wheel spins where those accelerations vanish."""
    dof = mb.dof
    qpos = mb.model.qpos0.copy()
    qvel = np.zeros(mb.model.nv)
    qvel[dof["x"]] = speed
    for end in ("front", "rear"):
        qvel[dof[f"{end}_spin"]] = speed / mb.bike.radii[end]
    # Pressed into the road (a stiff contact has no slope above it).
    qpos[2] = -mb.bike.mass * 9.81 / stiffness
    positions, spins = [dof["z"], dof["pitch"]], [dof["front_spin"], dof["rear_spin"]]
    rows = positions + spins

    def state(x):
        dq = np.zeros(mb.model.nv)
        dq[positions] = x[:2]
        v = qvel.copy()
        v[spins] += x[2:]
        return mb.perturbed(qpos, dq), v

    for _ in range(40):
        a = mb.accelerations(qpos, qvel)[rows]
        jac = np.empty((4, 4))
        for k in range(4):
            x = np.zeros(4)
            x[k] = 1e-8
            jac[:, k] = (mb.accelerations(*state(x))[rows] - a) / 1e-8
        x = np.linalg.solve(jac, -a)
        qpos, qvel = state(x)
        if np.max(np.abs(x)) < 1e-13:
            break
    return qpos, qvel


def state_matrix(mb: Multibody, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """d(dq, qvel)/dt against (dq, qvel) at the state, 2 nv x 2 nv, where the
    rear frame does not turn (its angular velocity is zero, so the
    tangent-space position rates are the velocities)."""
    nv = mb.model.nv
    a = np.zeros((2 * nv, 2 * nv))
    a[:nv, nv:] = np.eye(nv)
    for i in range(nv):
        dq = np.zeros(nv)
        dq[i] = POSITION_STEP
        a[nv:, i] = (mb.accelerations(mb.perturbed(qpos, dq), qvel)
                     - mb.accelerations(mb.perturbed(qpos, -dq), qvel)) / (2 * POSITION_STEP)
        dv = np.zeros(nv)
        dv[i] = VELOCITY_STEP
        a[nv:, nv + i] = (mb.accelerations(qpos, qvel + dv) - mb.accelerations(qpos, qvel - dv)) / (2 * VELOCITY_STEP)
    return a


def _heading_transform(mb: Multibody, qpos: np.ndarray, qvel: np.ndarray, n: int) -> np.ndarray:
    """The change of coordinates that makes the heading one coordinate:
    turning the whole bike about the road normal by `h` moves the rear
    frame's tangent angles by `h R^T e_z` (R its orientation: at a pitched
    frame the yaw and the roll angle both change) and its velocity by `h e_z
    x v`. In the new coordinates the yaw dof's entry is `h`, the roll's and
    pitch's are taken at constant heading, and the velocities are relative
    to the heading (`v_y' = v_y - V h`): the heading and the sideways
    position then leave every force unchanged and drop out."""
    nv, dof = mb.model.nv, mb.dof
    rot = np.empty(9)
    mb.mujoco.mju_quat2Mat(rot, qpos[3:7])
    axis = rot.reshape(3, 3).T @ np.array([0.0, 0.0, 1.0])
    t = np.eye(n)
    yaw = dof["yaw"]
    t[dof["roll"], yaw] = -axis[0] / axis[2]
    t[dof["pitch"], yaw] = -axis[1] / axis[2]
    t[yaw, yaw] = 1.0 / axis[2]
    t[nv + dof["x"], yaw] = qvel[dof["y"]] / axis[2]
    t[nv + dof["y"], yaw] = -qvel[dof["x"]] / axis[2]
    return t


def lateral_block(mb: Multibody, a: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, extra: list[int] = ()) -> np.ndarray:
    """The lateral motion's state matrix, in (roll, steer, [body lean],
    heading-relative sideways velocity, roll rate, yaw rate, steer rate,
    [body lean rate], and the states `extra`), from the state matrix `a` of
    (dq, qvel, ...) at straight running (qpos, qvel)."""
    t = _heading_transform(mb, qpos, qvel, a.shape[0])
    a = t @ a @ np.linalg.inv(t)
    keep = _lateral(mb, extra)
    return a[np.ix_(keep, keep)]


def _lateral(mb: Multibody, extra) -> list[int]:
    """The lateral block's entries of the state (dq, qvel, ...)."""
    nv, dof = mb.model.nv, mb.dof
    lean = ["body_lean"] if "body_lean" in dof else []
    return [dof[k] for k in ("roll", "steer", *lean)] + [nv + dof[k] for k in ("y", "roll", "yaw", "steer", *lean)] + list(extra)


def _sorted(lam: np.ndarray) -> np.ndarray:
    return lam[np.lexsort((lam.imag, lam.real))]


def eigenvalues(bike: Bike | str, speed, *, contact: core.RigidRolling = BENCHMARK_CONTACT,
                initial_temperature: Quantity = "25 degC", road_grip: float = 1.0,
                steering_damping: Quantity = 0.0) -> np.ndarray:
    """Eigenvalues (1/s, complex, sorted by real part then imaginary part)
    of the lateral motion linearized about straight running at `speed`;
    a benchmark bike's wheels roll on `contact`, a full bike on its tires
    (their thermal state frozen at `initial_temperature`, on a road of
    `road_grip`; the rider's bars free, no lean command, unless
    `steering_damping`, N m s/rad: the rider's arms on the bars, as the
    virtual rider's `steer_rate` gain has them, or a steering damper).

    >>> eigenvalues("meijaard_benchmark", "5 m/s")  # weave pair, capsize, castering
    >>> eigenvalues("pre_moto3", "20 m/s")  # weave, wobble, capsize, the upper body's sway, tire relaxation
    """
    bike = Bike.load(bike) if isinstance(bike, str) else bike
    v = si(speed, "m/s", "speed")
    if not (v >= 0 and np.isfinite(v)):
        raise ParameterError(f"speed = {speed}: must be a finite speed, 0 or more")
    if bike.spec.model == "full":
        if not v > 0:
            raise ParameterError(f"speed = {speed}: a bike on tires is linearized rolling, above 0")
        c = si(steering_damping, "N*m*s/rad", "steering_damping")
        if not (c >= 0 and np.isfinite(c)):
            raise ParameterError(f"steering_damping = {steering_damping}: must be finite and not negative")
        tires = OnTires(bike, v, initial_temperature=initial_temperature, road_grip=road_grip, steering_damping=c)
        return _sorted(np.linalg.eigvals(tires.lateral_block(tires.straight_running())))
    mb = Multibody(bike, contact=contact)
    qpos, qvel = straight_running(mb, v, contact.stiffness)
    lam = np.linalg.eigvals(lateral_block(mb, state_matrix(mb, qpos, qvel), qpos, qvel))
    lam = lam[np.abs(lam) < CONTACT_MODE_RATE]
    return _sorted(lam)


def _alphas(nv: int) -> list[int]:
    """Where alpha' front and rear are in a bike on tires' state (dq, qvel, slips)."""
    return [2 * nv + 1, 2 * nv + 3]


@dataclass(frozen=True)
class Steps:
    """Central-difference steps of a bike on tires: positions (m, rad),
    velocities (m/s, rad/s) and contact slips (-, rad).

    No stiff contact limits them now (the tire's radial stiffness, 1.9e5
    N/m, is in-plane and its static deflection is 6 mm): they are set by
    truncation against round-off. Velocities and slips have smooth forces
    (second order: the slips' entries move by 5e-9 of themselves at 1e-5,
    the velocities' by 1e-11; the inertial and aerodynamic terms are
    quadratic, exact for central differences), so velocities take a larger
    step. Positions meet a kink: the Magic Formula's cornering stiffness
    goes as 1 - PKY3 |gamma| (PKY3 = 0.25 in the shipped tires), so the
    relaxation length sigma_y = Kya / Cy has a corner at zero camber and
    the slip-angle rate against steer (the front camber follows it) an
    error of about 0.08 h (first order): 8e-8 at 1e-6. Below 1e-7 round-off
    takes over (6e-8 1/s on the capsize root). The eigenvalues change by
    less than 5e-7 of themselves when the steps grow tenfold, 1e-6 1/s
    when they shrink tenfold (tests/verification)."""

    position: float = 1e-6
    velocity: float = 1e-5
    slip: float = 1e-6


TIRE_STEPS = Steps()


@dataclass
class Running:
    """Straight running on tires: qpos, qvel, the contact slips (kappa',
    alpha' front, then rear) and the drive torque at the rear wheel, N m."""

    qpos: np.ndarray
    qvel: np.ndarray
    slips: np.ndarray
    torque: float


class OnTires:
    """A full bike on its tires for the linearization: its multibody (no
    contact: the road acts through the tires) and the core's bike
    (`rides._stepper`, on a straight at `speed`), whose forces at a state of
    the multibody and the contact slips (`derivatives`) are those of a ride
    without its rider (no steering torque, no lean command) and with the
    tires evaluated at the contact slips, advancing nothing. `gains` over
    the rider's are for a ride stepped on the same objects (a test's)."""

    def __init__(self, bike: Bike, speed: float, *, initial_temperature: Quantity = "25 degC", road_grip: float = 1.0,
                 gains: dict | None = None, timestep: float = 1e-3, steering_damping: float = 0.0):
        from . import maneuvers, rides

        self.bike = bike
        self.speed = speed
        self.mb = Multibody(bike, timestep=timestep)
        t0 = si(initial_temperature, "K", "initial_temperature", positive=True)
        ta, tt = si("25 degC", "K", "t_air"), si("35 degC", "K", "t_track")
        self.maneuver = maneuvers.straight(length="1000 m", speed=speed)
        self.stepper = rides._stepper(bike, self.mb, self.maneuver, gains=gains,
                                      t_air=ta, t_track=tt, initial_temperature=t0, ribs=None, thermal_dt="0.1 s",
                                      record_interval=0.01, road_grip=road_grip)
        self.nv = self.mb.model.nv
        self.steering_damping = steering_damping

    def forces(self, qpos: np.ndarray, qvel: np.ndarray, slips: np.ndarray, torque: float):
        """Puts the state into MuJoCo's data and the bike's forces into its
        `xfrc_applied` (`qfrc_applied` the steering damping's torque alone);
        the contact slips' rates and the wheels' own slips (kappa, alpha
        front, then rear)."""
        mj, m, d = self.mb.mujoco, self.mb.model, self.mb.data
        d.qpos[:], d.qvel[:] = qpos, qvel
        d.qfrc_applied[:] = 0.0
        steer = self.mb.dof["steer"]
        d.qfrc_applied[steer] = -self.steering_damping * qvel[steer]
        mj.mj_fwdPosition(m, d)
        mj.mj_fwdVelocity(m, d)
        rates, wheel = self.stepper.forces_at_contact_slips(d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.qvel,
                                                            d.xfrc_applied, slips.reshape(2, 2), torque)
        return np.ravel(rates), np.ravel(wheel)

    def derivatives(self, qpos: np.ndarray, qvel: np.ndarray, slips: np.ndarray, torque: float):
        """qacc and the contact slips' rates at the state."""
        rates, _ = self.forces(qpos, qvel, slips, torque)
        self.mb.mujoco.mj_forward(self.mb.model, self.mb.data)
        return self.mb.data.qacc.copy(), rates

    def straight_running(self) -> Running:
        """Upright, straight running at the speed: Newton's method on the
        height, pitch, fork and swingarm strokes, both spins, both kappa'
        and the drive torque, so that the forward, vertical, pitch,
        suspension and spin accelerations and both kappa' rates vanish."""
        from .rides import _place

        mb, bike, v = self.mb, self.bike, self.speed
        dof, nv = mb.dof, self.nv
        # From where a ride starts: each wheel sunk by its static deflection and rolling.
        _place(mb, self.maneuver)
        state = Running(mb.data.qpos.copy(), mb.data.qvel.copy(), np.zeros(4), 0.0)
        positions = [dof[k] for k in ("z", "pitch", "fork", "swingarm")]
        spins = [dof["front_spin"], dof["rear_spin"]]
        rows = [dof["x"], *positions, *spins]
        # Unknowns: the positions (m, rad), the spins (rad/s), kappa' front and rear, the torque (N m).
        scale = np.array([1e-7] * 4 + [1e-6] * 2 + [1e-8] * 2 + [1e-3])

        def moved(s: Running, u: np.ndarray) -> Running:
            dq = np.zeros(nv)
            dq[positions] = u[:4]
            qv = s.qvel.copy()
            qv[spins] += u[4:6]
            slips = s.slips.copy()
            slips[[0, 2]] += u[6:8]
            return Running(mb.perturbed(s.qpos, dq), qv, slips, s.torque + u[8])

        def residual(s: Running) -> np.ndarray:
            qacc, rates = self.derivatives(s.qpos, s.qvel, s.slips, s.torque)
            return np.concatenate([qacc[rows], rates[[0, 2]]])

        lost = ParameterError(f"eigenvalues: {bike.name} found no straight running at {v:g} m/s (at this speed a "
                              "wheel leaves the road or the drive cannot hold it)")
        for _ in range(50):
            r = residual(state)
            jac = np.empty((9, 9))
            for k in range(9):
                u = np.zeros(9)
                u[k] = scale[k]
                jac[:, k] = (residual(moved(state, u)) - r) / scale[k]
            try:
                u = np.linalg.solve(jac, -r)
            except np.linalg.LinAlgError:
                raise lost from None
            if not np.all(np.isfinite(u)):
                raise lost
            state = moved(state, u)
            if np.max(np.abs(u / scale)) < 1e-5:
                break
        else:
            raise lost
        if state.torque < 0:
            raise ParameterError(f"eigenvalues: {bike.name} at {v:g} m/s needs a braking torque to run steadily")
        return state

    def state_matrix(self, s: Running, steps: Steps = TIRE_STEPS) -> np.ndarray:
        """d(dq, qvel, slips)/dt against (dq, qvel, slips) at `s`, by central
        differences; the rear frame does not turn there, so the tangent
        positions' rates are the velocities."""
        nv = self.nv
        n = 2 * nv + 4
        a = np.zeros((n, n))
        a[:nv, nv:2 * nv] = np.eye(nv)

        def rates(qpos, qvel, slips):
            qacc, r = self.derivatives(qpos, qvel, slips, s.torque)
            return np.concatenate([qacc, r])

        for i in range(nv):
            dq = np.zeros(nv)
            dq[i] = steps.position
            a[nv:, i] = (rates(self.mb.perturbed(s.qpos, dq), s.qvel, s.slips)
                         - rates(self.mb.perturbed(s.qpos, -dq), s.qvel, s.slips)) / (2 * steps.position)
            dv = np.zeros(nv)
            dv[i] = steps.velocity
            a[nv:, nv + i] = (rates(s.qpos, s.qvel + dv, s.slips) - rates(s.qpos, s.qvel - dv, s.slips)) / (2 * steps.velocity)
        for k in range(4):
            ds = np.zeros(4)
            ds[k] = steps.slip
            a[nv:, 2 * nv + k] = (rates(s.qpos, s.qvel, s.slips + ds) - rates(s.qpos, s.qvel, s.slips - ds)) / (2 * steps.slip)
        return a

    def lateral_block(self, s: Running, steps: Steps = TIRE_STEPS) -> np.ndarray:
        """The lateral block: roll, steer, [body lean], v_y', roll rate, yaw
        rate, steer rate, [body lean rate], alpha' front, alpha' rear."""
        return lateral_block(self.mb, self.state_matrix(s, steps), s.qpos, s.qvel, _alphas(self.nv))

    def lateral_state(self, s: Running, qvel: np.ndarray, slips: np.ndarray) -> np.ndarray:
        """The lateral block's coordinates of a state at the running
        positions `s.qpos` with velocities `qvel` and contact slips `slips`."""
        nv = self.nv
        x = np.concatenate([np.zeros(nv), qvel - s.qvel, slips - s.slips])
        return (_heading_transform(self.mb, s.qpos, s.qvel, 2 * nv + 4) @ x)[_lateral(self.mb, _alphas(nv))]
