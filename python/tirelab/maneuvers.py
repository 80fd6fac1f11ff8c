"""Quasi-steady motorcycle telemetry generator: a stand-in for the multibody
model, so that a demo and tests need no external data.

Assumptions (docs/physics.md, "Telemetry generator"): the bike and rider are
one point mass moving at the path speed on a planar path; the lean angle
balances gravity and the centripetal force, tan(phi) = a_y / g, and both
tires have camber equal to the lean (steer and tire width neglected);
longitudinal load transfer m a_x h / wheelbase, no lateral load transfer (a
single-track vehicle); each tire carries lateral force in proportion to its
load, Fy = Fz a_y / g; the rear tire drives against drag and rolling
resistance, braking is split front/rear; slips come from a linear tire with
camber thrust, Fy = -Fz (k_alpha alpha + k_gamma gamma), Fx = Fz k_kappa kappa (the
signs of MF-Tyre: positive slip angle and positive camber push to -y).
Signs are ISO 8855 / TYDEX (docs/conventions.md): y to the left, a left turn
has a_y > 0 and camber < 0 (wheel top leaning left).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .errors import ParameterError
from .telemetry import CHANNELS, Telemetry
from .tire import Tire
from .units import si, unit_hint

G = 9.81
RHO_AIR = 1.2
SI_UNITS = {name: unit for name, (unit, _, _) in CHANNELS.items()}  # each channel in its SI unit


@dataclass(frozen=True)
class LinearTire:
    """Normalized linear stiffnesses (per unit Fz). Defaults are typical of
    racing motorcycle tires (Cossalter, Motorcycle Dynamics, 2006, ch. 2):
    cornering 12-14 /rad, camber 0.8-0.9 /rad, longitudinal 15 /unit slip."""

    k_alpha: float = 13.0
    k_gamma: float = 0.85
    k_kappa: float = 15.0


@dataclass(frozen=True)
class Motorcycle:
    """Point-mass motorcycle with rider. Bike mass and wheelbase: Table 1 of
    the thermoRIDE paper (Pre-Moto3 prototype, 110 kg, 1290 mm); rider mass,
    centre-of-mass position, drag area, rolling resistance and brake split
    are assumptions."""

    bike_mass: float = 110.0
    rider_mass: float = 70.0
    wheelbase: float = 1.29
    cg_to_rear_axle: float = 0.645
    cg_height: float = 0.55
    drag_area: float = 0.30
    rolling_resistance: float = 0.015
    brake_front_share: float = 0.75
    front_tire: LinearTire = field(default_factory=lambda: LinearTire(13.0, 0.85, 15.0))
    rear_tire: LinearTire = field(default_factory=lambda: LinearTire(12.0, 0.80, 15.0))

    @property
    def mass(self) -> float:
        return self.bike_mass + self.rider_mass

    @classmethod
    def of_bike(cls, bike) -> "Motorcycle":
        """The point mass of a bike file (`tirelab.vehicle.Bike`): its and its
        rider's mass and centre of mass, wheelbase, drag area and brake split;
        the rolling resistance the default's."""
        com = bike.centre_of_mass
        aero, brakes = bike.spec.aero, bike.spec.brakes
        rider = bike.spec.rider.mass if bike.spec.rider is not None else 0.0
        return cls(bike_mass=bike.mass - rider, rider_mass=rider, wheelbase=bike.wheelbase,
                   cg_to_rear_axle=float(com[0] - bike.side_view.rear_axle[0]), cg_height=float(com[1]),
                   drag_area=aero.drag_area if aero is not None else cls.drag_area,
                   brake_front_share=brakes.front_share if brakes is not None else cls.brake_front_share)


@dataclass(frozen=True)
class Conditions:
    """Weather and sampling: `t_air`, `t_track` (K; or "25 degC") and
    `rate` (samples per second, Hz; or "200 Hz"). A bare number is SI."""

    t_air: float = 298.15
    t_track: float = 308.15
    rate: float = 100.0

    def __post_init__(self):
        for name in ("t_air", "t_track"):
            value = getattr(self, name)
            try:
                object.__setattr__(self, name, si(value, "K", name, positive=True))
            except ParameterError as e:
                unit = value.split(maxsplit=1)[-1] if isinstance(value, str) else ""
                raise ParameterError(f"{e}{unit_hint(unit, 'K')}") from None
        object.__setattr__(self, "rate", si(self.rate, "Hz", "rate", positive=True))


#: The most samples a generated run may hold (28 h at 100 Hz): sizes are checked before allocating.
MAX_SAMPLES = 10_000_000
#: The most lateral acceleration the generator makes (a racing motorcycle leans about 56 deg).
MAX_LATERAL_G = 1.5


def _positive(**values) -> list[float]:
    """Each dimensional argument in SI (values given as (value, SI unit)): a
    quantity, a string with a unit, or a bare SI number; each must be positive."""
    return [si(v, unit, k, positive=True) for k, (v, unit) in values.items()]


def _times(duration: float, rate: float, what: str = "duration") -> np.ndarray:
    """Sample times 0..duration at `rate`, refused before allocating if there would be more than MAX_SAMPLES."""
    n = duration * rate + 1
    if not n <= MAX_SAMPLES:
        raise ParameterError(f"{what} = {duration:g} s at rate = {rate:g} Hz would make {n:.3g} samples, more "
                             f"than the {MAX_SAMPLES:.0e} a generated run may hold")
    return np.arange(0.0, duration + 0.5 / rate, 1.0 / rate)


def _lateral_limit(a_y: float, what: str, speed) -> None:
    """Refuses a maneuver that needs more lateral acceleration than MAX_LATERAL_G;
    `speed` the argument as given (a bare number is m/s: said so)."""
    if a_y > MAX_LATERAL_G * G:
        bare = isinstance(speed, (int, float)) and not isinstance(speed, bool)
        hint = f"; a bare speed is m/s: write e.g. '{speed:g} km/h'" if bare else ""
        raise ParameterError(f"{what} needs {a_y / G:.2f} g of lateral acceleration, above {MAX_LATERAL_G:g} g "
                             f"(as far as a motorcycle leans{hint})")


def _path_kinematics(x_path, y_path, speed: np.ndarray, rate: float, duration: float):
    """Samples a planar path (x, y arrays) at constant sample rate with speed
    profile `speed(s)`: returns t, a_y (lateral, positive left) and a_x.
    The curvature comes from second-order differences everywhere, the ends
    included (first-order ones there halved it at t = 0: a camber jump of
    15-20 deg in the first sample of a slalom)."""
    dx, dy = np.gradient(x_path, edge_order=2), np.gradient(y_path, edge_order=2)
    ddx, ddy = np.gradient(dx, edge_order=2), np.gradient(dy, edge_order=2)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x_path), np.diff(y_path)))])
    curvature = (dx * ddy - dy * ddx) / np.hypot(dx, dy) ** 3
    t = _times(duration, rate)
    v = speed(t)
    st = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) / rate)])
    if st[-1] > s[-1]:
        raise ParameterError("maneuver: the path is shorter than the distance covered")
    kappa = np.interp(st, s, curvature)
    a_x = np.gradient(v, t)
    return t, v, v * v * kappa, a_x


def _tires_from_motion(bike: Motorcycle, tires: dict[str, Tire], t, v, a_y, a_x, cond: Conditions, *,
                       camber: np.ndarray | None = None, slips: str = "linear", t_air=None, t_track=None,
                       source: str = "generated") -> dict[str, Telemetry]:
    """Both tires' telemetry for the motion (t, v, a_y, a_x). `camber` the
    bike's lean if known (default the point mass's, -atan(a_y / g)); `slips`
    "linear" (the linear tire) or "mf" (the slips at which the tire's Magic
    Formula gives these forces, `mf_slips`); `t_air`, `t_track` arrays
    instead of the conditions' constants."""
    m, p = bike.mass, bike.wheelbase
    if camber is None:
        camber = -np.arctan2(a_y, G)  # ISO: positive camber = wheel top to the right (right turn)
    transfer = m * a_x * bike.cg_height / p
    fz = {
        "front": m * G * bike.cg_to_rear_axle / p - transfer,
        "rear": m * G * (p - bike.cg_to_rear_axle) / p + transfer,
    }
    resist = 0.5 * RHO_AIR * bike.drag_area * v * v + bike.rolling_resistance * m * G
    need = m * a_x + resist
    fx = {
        "front": np.where(need < 0, need * bike.brake_front_share, 0.0),
        "rear": np.where(need < 0, need * (1 - bike.brake_front_share), need),
    }
    out = {}
    for wheel, lin in (("front", bike.front_tire), ("rear", bike.rear_tire)):
        tire = tires[wheel]
        load = np.maximum(fz[wheel], 0.0)
        fy = load * a_y / G
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.where(load > 0, -(fy / np.where(load > 0, load, 1.0) + lin.k_gamma * camber) / lin.k_alpha, 0.0)
            kappa = np.where(load > 0, fx[wheel] / np.where(load > 0, load, 1.0) / lin.k_kappa, 0.0)
        fx_w = np.where(load > 0, fx[wheel], 0.0)
        notes = ()
        if slips == "mf" and tire.spec.mechanics is not None:
            kappa, alpha, beyond = mf_slips(tire, load, fx_w, fy, camber, v, kappa, alpha)
            if beyond.any():
                first = float(t[np.argmax(beyond)])
                notes = (f"{int(beyond.sum())} rows ({beyond.sum() / len(t):.1%}, from t = {first:.2f} s) need more "
                         f"grip than {tire.name}'s Magic Formula has: held at its peak",)
        df = pd.DataFrame({
            "t": t, "Fz": fz[wheel], "Fx": fx_w, "Fy": fy,
            "vx": v, "slip_ratio": kappa, "slip_angle": alpha,
            "omega": wheel_spin(tire, load, v, kappa, camber), "camber": camber,
            "T_air": np.full_like(t, cond.t_air) if t_air is None else t_air,
            "T_track": np.full_like(t, cond.t_track) if t_track is None else t_track,
        })
        out[wheel] = Telemetry.from_dataframe(df, units=SI_UNITS, source=f"<{source} {wheel}>")
        out[wheel].notes = notes
    return out


#: The slip solve: Newton steps at most this large (rad, and unit slip),
#: |slip angle| and |slip ratio| held within SLIP_BOUNDS (rad, 1), and the
#: force residual that ends it, as a share of Fz.
MAX_SLIP_STEP = 0.02
SLIP_BOUNDS = (0.35, 0.5)
SLIP_TOLERANCE = 1e-6
#: A row whose forces stay this far (share of Fz) from the wanted ones is beyond the tire's peak.
BEYOND_PEAK = 1e-3


def mf_slips(tire: Tire, fz, fx, fy, camber, vx, kappa0, alpha0, iterations: int = 60):
    """The slip ratio and slip angle at which the tire's Magic Formula (at
    its inflation pressure, nominal grip, steady state) gives Fx and Fy at
    the load, camber and speed of each row: Newton's method on each slip
    against its own force (the cross terms of combined slip left to the
    iteration), from the linear tire's slips. A row whose force is beyond
    the tire's peak ends at the slip of the largest force it reaches (the
    Newton step is taken only while the force still grows with the slip).
    Returns kappa, alpha and the rows beyond the peak (a boolean mask)."""
    from .magic_formula import MagicFormula

    mf = MagicFormula.of_tire(tire)
    p = tire.spec.inflation.pressure
    fz, fx, fy, camber, vx = (np.asarray(a, dtype=float) for a in (fz, fx, fy, camber, vx))
    kappa = np.clip(np.asarray(kappa0, dtype=float).copy(), -SLIP_BOUNDS[1], SLIP_BOUNDS[1])
    alpha = np.clip(np.asarray(alpha0, dtype=float).copy(), -SLIP_BOUNDS[0], SLIP_BOUNDS[0])
    loaded = fz > 0
    speed = np.maximum(np.abs(vx), 0.1)
    h = 1e-6

    def forces(k, a):
        f = mf.forces(fz=fz, kappa=k, alpha=a, gamma=camber, vx=speed, pressure=p, limits=False)
        return f[0], f[1]

    for _ in range(iterations):
        gx, gy = forces(kappa, alpha)
        rx, ry = gx - fx, gy - fy
        if np.all(~loaded | ((np.abs(rx) < SLIP_TOLERANCE * np.maximum(fz, 1)) & (np.abs(ry) < SLIP_TOLERANCE * np.maximum(fz, 1)))):
            break
        dx = (forces(kappa + h, alpha)[0] - gx) / h
        dy = (forces(kappa, alpha + h)[1] - gy) / h
        # Fx rises with kappa and Fy falls with alpha (ISO) below the peak; past it, back towards it.
        flat = 1e-3 * np.maximum(fz, 1.0)
        past_x, past_y = dx <= flat, dy >= -flat
        sx = np.where(past_x, -np.sign(kappa) * 0.25 * MAX_SLIP_STEP, -rx / np.where(past_x, 1.0, dx))
        sy = np.where(past_y, -np.sign(alpha) * 0.25 * MAX_SLIP_STEP, -ry / np.where(past_y, -1.0, dy))
        kappa = np.clip(kappa + np.clip(sx, -MAX_SLIP_STEP, MAX_SLIP_STEP), -SLIP_BOUNDS[1], SLIP_BOUNDS[1])
        alpha = np.clip(alpha + np.clip(sy, -MAX_SLIP_STEP, MAX_SLIP_STEP), -SLIP_BOUNDS[0], SLIP_BOUNDS[0])
    gx, gy = forces(kappa, alpha)
    beyond = loaded & (np.hypot(gx - fx, gy - fy) > BEYOND_PEAK * np.maximum(fz, 1.0))
    return np.where(loaded, kappa, 0.0), np.where(loaded, alpha, 0.0), beyond


def wheel_spin(tire: Tire, fz, vx, kappa, camber) -> np.ndarray:
    """The wheel spin of the tire components, omega = vx (1 + kappa) / Re:
    Re the effective rolling radius of the tire's Magic Formula at that load,
    camber and spin, at the tire's inflation pressure (the unloaded radius for
    a tire without one), so that generated telemetry spins the wheel as a
    coupled run does."""
    if tire.spec.mechanics is None:
        return vx * (1 + kappa) / tire.spec.geometry.unloaded_radius
    from .magic_formula import MagicFormula

    out = MagicFormula.of_tire(tire).evaluate(fz=fz, kappa=kappa, gamma=camber, vx=vx,
                                              pressure=tire.spec.inflation.pressure, limits="off")
    return out["omega"].to_numpy()


def default_tires(tires: dict | None = None) -> dict:
    """`tires`, or the generator's own: the 600-class pair the paper's bike rides."""
    return tires or {"front": Tire.load("front_120_70_ZR17"), "rear": Tire.load("rear_180_55_ZR17")}


LINES = {"tight": 1.0, "wide": 2.0}


def slalom(*, speed: float = 60 / 3.6, cone_spacing: float = 20.0, line: str | float = "tight", duration: float = 60.0,
           bike: Motorcycle = Motorcycle(), tires: dict[str, Tire] | None = None,
           conditions: Conditions = Conditions()) -> dict[str, Telemetry]:
    """Slalom through cones `cone_spacing` (m) apart at constant `speed`
    (m/s) for `duration` (s). The path y = A cos(pi x / spacing) passes each
    cone at lateral distance A: `line` "tight" (A = 1 m), "wide" (A = 2 m), or
    A (m). Each takes a pint quantity, a string with a unit ("60 km/h") or a
    bare SI number."""
    if isinstance(line, str) and line in LINES:
        amplitude = LINES[line]
    else:
        try:
            amplitude = si(line, "m", "line", positive=True)
        except ParameterError as e:
            raise ParameterError(f"{e} (use tight, wide or an amplitude like '1.5 m')") from None
    given = speed
    speed, cone_spacing, duration = _positive(speed=(speed, "m/s"), cone_spacing=(cone_spacing, "m"),
                                              duration=(duration, "s"))
    # The peak lateral acceleration of the path, v^2 A (pi / spacing)^2, before any allocation.
    _lateral_limit(speed ** 2 * amplitude * (np.pi / cone_spacing) ** 2,
                   f"slalom: speed = {speed:g} m/s through cones {cone_spacing:g} m apart on a {amplitude:g} m line",
                   given)
    _times(duration, conditions.rate)  # the sample count, checked before the path is built
    length = speed * duration * 1.2 + 4 * cone_spacing
    points = int(length / 0.05) + 2
    if points > MAX_SAMPLES:
        raise ParameterError(f"slalom: speed = {speed:g} m/s for duration = {duration:g} s is a path of {length:.3g} m, "
                             f"more than the {MAX_SAMPLES * 0.05:.0e} m the generator draws")
    x = np.linspace(0.0, length, points)
    y = amplitude * np.cos(np.pi * x / cone_spacing)
    t, v, a_y, a_x = _path_kinematics(x, y, lambda t: np.full_like(t, speed), conditions.rate, duration)
    return _tires_from_motion(bike, default_tires(tires), t, v, a_y, a_x, conditions)


def corner(*, speed: float = 60 / 3.6, radius: float = 30.0, duration: float = 30.0, direction: str = "left",
           bike: Motorcycle = Motorcycle(), tires: dict[str, Tire] | None = None,
           conditions: Conditions = Conditions()) -> dict[str, Telemetry]:
    """Steady cornering on a circle of `radius` (m) at `speed` (m/s) for
    `duration` (s); each a pint quantity, a string with a unit or a bare SI number."""
    given = speed
    speed, radius, duration = _positive(speed=(speed, "m/s"), radius=(radius, "m"), duration=(duration, "s"))
    if direction not in ("left", "right"):
        raise ParameterError(f"corner direction '{direction}': use left or right")
    _lateral_limit(speed ** 2 / radius, f"corner: speed = {speed:g} m/s on radius = {radius:g} m", given)
    t = _times(duration, conditions.rate)
    v = np.full_like(t, speed)
    a_y = np.full_like(t, (1 if direction == "left" else -1) * speed**2 / radius)
    return _tires_from_motion(bike, default_tires(tires), t, v, a_y, np.zeros_like(t), conditions)


def straight(*, top_speed: float = 100 / 3.6, acceleration: float = 4.0, braking: float = 8.0, hold: float = 2.0,
             start_speed: float = 0.0, bike: Motorcycle = Motorcycle(), tires: dict[str, Tire] | None = None,
             conditions: Conditions = Conditions()) -> dict[str, Telemetry]:
    """Straight line: accelerate from `start_speed` (m/s) to `top_speed`
    (m/s) at `acceleration` (m/s^2), hold for `hold` (s), brake to rest at
    `braking` (m/s^2); each a pint quantity, a string with a unit or a bare SI number."""
    top_speed, acceleration, braking, hold = _positive(top_speed=(top_speed, "m/s"),
                                                       acceleration=(acceleration, "m/s^2"),
                                                       braking=(braking, "m/s^2"), hold=(hold, "s"))
    start_speed = si(start_speed, "m/s", "start_speed")
    if not 0 <= start_speed <= top_speed:
        raise ParameterError(f"start_speed = {start_speed:g} m/s: must be between 0 and top_speed = {top_speed:g} m/s")
    t1 = (top_speed - start_speed) / acceleration
    t2 = t1 + hold
    t3 = t2 + top_speed / braking
    t = _times(t3, conditions.rate, what="straight: the run top_speed / acceleration + hold + top_speed / braking")
    v = np.clip(np.where(t < t1, start_speed + acceleration * t, np.where(t < t2, top_speed, top_speed - braking * (t - t2))), 0, None)
    a_x = np.where(t < t1, acceleration, np.where(t < t2, 0.0, np.where(v > 0, -braking, 0.0)))
    return _tires_from_motion(bike, default_tires(tires), t, v, np.zeros_like(t), a_x, conditions)
