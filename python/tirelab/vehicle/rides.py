"""A ride: the bike, its rider and both coupled tires through a maneuver.

Each step of the multibody model: MuJoCo computes positions and velocities
(`mj_step1`); the core, in one call (`_core.BikeStepper`), has the rider
steer and ride, finds each tire's contact and load, steps both coupled
tires (Magic Formula with relaxation, grip from the tread temperature,
pressure from the inner air; the thermal models at their own step) and the
drive, brakes and aero, and writes the forces into MuJoCo's data; MuJoCo
integrates (`mj_step2`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from .. import _core
from .. import contract as core
from ..coupled import MECHANICS_DT, _component_configs
from ..errors import ParameterError
from ..units import Quantity, si
from .bike import Bike
from .maneuvers import Maneuver
from .multibody import GRAVITY, Multibody

#: Air density, kg/m^3 (ISA sea level, 15 degC).
AIR_DENSITY = 1.225
#: A roll beyond this ends the ride as a crash, rad; so does a path error beyond MAX_PATH_ERROR, m.
CRASH_ROLL = math.radians(70)
MAX_PATH_ERROR = 5.0


VEHICLE_CHANNELS: tuple[str, ...] = tuple(_core.VEHICLE_CHANNELS)
TIRE_CHANNELS: tuple[str, ...] = (*_core.WHEEL_INPUTS, *_core.TIRE_OUTPUTS)


@dataclass(frozen=True)
class Crash:
    t: float
    reason: str

    def __str__(self) -> str:
        return f"crashed at t = {self.t:.1f} s: {self.reason}"


@dataclass
class RideTire:
    """One tire through the ride, one row per record, SI: `inputs`, the
    wheel state it saw and its forces and spin (the source paper's Table 2
    channels, as a `Telemetry` takes them: `telemetry()`); `forces` and
    `channels` as `simulate_tire` gives them (TIRE_OUTPUTS: forces,
    moments, spin, powers, grip, pressure, patch, layer temperatures; and
    the thermal channels joined with them); `table`, everything recorded."""

    table: pd.DataFrame
    #: The inflation's ambient pressure, Pa (the absolute inner-air pressure is the gauge plus it).
    ambient_pressure: float

    @cached_property
    def inputs(self) -> pd.DataFrame:
        from ..telemetry import CHANNELS

        df = self.table[[c for c in CHANNELS if c != "t"]].copy()
        df.attrs["units"] = {c: CHANNELS[c][0] for c in df.columns}
        return df

    def telemetry(self):
        """The inputs as a `Telemetry`, e.g. to run the tire again on its own:
        `tirelab.simulate_tire(tire, ride.rear.telemetry())`."""
        from ..telemetry import Telemetry

        inputs = self.inputs
        return Telemetry.from_dataframe(inputs.reset_index(), units={"t": "s", **inputs.attrs["units"]},
                                        source="ride tire inputs")

    @cached_property
    def forces(self) -> pd.DataFrame:
        from ..thermal import OUTPUT_UNITS

        df = self.table[list(_core.TIRE_OUTPUTS)].copy()
        df.attrs["units"] = {c: OUTPUT_UNITS[c] for c in df.columns}
        return df

    @cached_property
    def channels(self) -> pd.DataFrame:
        from ..thermal import LAYERS, OUTPUT_UNITS, SENSOR_CHANNELS, WHEEL_CHANNELS

        f = self.forces
        optional = (*WHEEL_CHANNELS, *SENSOR_CHANNELS)
        thermal = pd.DataFrame({**{f"T_{layer}": f[f"T_{layer}"] for layer in LAYERS}, "T_inner_air": f["T_inner_air"],
                                "p_inner_air": f["p_gauge"] + self.ambient_pressure, "p_inner_air_gauge": f["p_gauge"],
                                **{c: f[c] for c in f if c.startswith("patch_")},
                                **{c: f[c] for c in optional if f[c].notna().any()}})
        # The wheel's and sensors' columns are NaN without them: left out.
        joined = thermal.join(f.drop(columns=["p_gauge", *optional, *[c for c in f if c in thermal]]))
        joined.attrs["units"] = {c: OUTPUT_UNITS[c] for c in joined.columns}
        return joined


@dataclass
class RideResult:
    bike: Bike
    maneuver: Maneuver
    #: The vehicle's channels (VEHICLE_CHANNELS and the accelerations ax, ay), SI, indexed by t.
    vehicle: pd.DataFrame
    front: RideTire
    rear: RideTire
    crashed: Crash | None
    #: Energy the tires' mechanics dissipated, J ({"front"|"rear": {"sliding", "tread"}}).
    dissipated: dict
    #: Work of each applied force, J (`_core.WORK_NAMES`), and the multibody's
    #: mechanical energy (kinetic and potential, springs included) at the start and end, J.
    work: dict
    energy: tuple[float, float]
    wall_time: float

    def summary(self) -> dict:
        v = self.vehicle
        out = {
            "bike": self.bike.name,
            "maneuver": self.maneuver.name,
            "duration[s]": float(v.index[-1] - v.index[0]) if len(v) else 0.0,
            "crashed": str(self.crashed) if self.crashed else None,
            "mean_speed[m/s]": float(v["speed"].mean()),
            "peak_abs_roll[deg]": float(np.degrees(v["roll"].abs().max())),
            "realtime_factor[-]": float((v.index[-1] - v.index[0]) / self.wall_time) if self.wall_time > 0 else None,
        }
        from ..metrics import window_summary

        for end, tire in (("front", self.front), ("rear", self.rear)):
            f = tire.forces
            w = self.bike.tires[end].spec.window
            window = window_summary(tire.channels, w.lower, w.optimum, w.upper)["window"]
            out[end] = {
                "mean_abs_Fx[N]": float(f["Fx"].abs().mean()),
                "mean_abs_Fy[N]": float(f["Fy"].abs().mean()),
                "peak_T_tread_core[degC]": float(f["T_tread_core"].max() - 273.15),
                "final_T_tread_core[degC]": float(f["T_tread_core"].iloc[-1] - 273.15),
                # What the infrared sensor reads at the centre third (NaN without one).
                "final_T_ir_centre[degC]": float(f["T_ir_centre"].iloc[-1] - 273.15),
                # The tread core against the compound's window (`metrics.window_summary`).
                "warm_up_time[s]": window["warm_up_time[s]"],
                "time_in_window[s]": window["time_in[s]"],
                "dissipated[J]": {k: float(x) for k, x in self.dissipated[end].items()},
            }
        return out


    def plot(self, path=None):
        """The path with its cones, roll and speed, both tires' forces and
        tread layers with the compound windows (`tirelab.plots.ride`)."""
        from .. import plots

        return plots.ride(self, path)

    def files(self) -> dict[str, pd.DataFrame]:
        """The channels as written: each column's unit in its name (SI but
        angles in deg, temperatures in degC, pressures in bar)."""
        def labelled(df: pd.DataFrame) -> pd.DataFrame:
            out = {"t[s]": df.index.to_numpy()}
            for c in df.columns.drop("t", errors="ignore"):
                unit, scale, offset = _FILE_UNITS.get(c, _unit_of(c))
                out[f"{c}[{unit}]"] = df[c].to_numpy() * scale + offset
            return pd.DataFrame(out)

        return {"vehicle": labelled(self.vehicle), "front": labelled(self.front.table), "rear": labelled(self.rear.table)}

    def write(self, folder, figures: bool = True):
        """vehicle.csv, front.csv, rear.csv, summary.json and ride.png into
        `folder`, all in place or none."""
        import json

        from ..output import in_place

        def fill(tmp):
            for name, df in self.files().items():
                df.to_csv(tmp / f"{name}.csv", index=False, float_format="%.6g")
            (tmp / "summary.json").write_text(json.dumps(self.summary(), indent=2))
            if figures:
                self.plot(path=tmp / "ride.png")

        return in_place(folder, fill)


#: File units of the channels: (unit, scale, offset) from SI.
_DEG = ("deg", 180 / math.pi, 0.0)
_FILE_UNITS = {
    "heading": _DEG, "roll": _DEG, "target_roll": _DEG, "steer": _DEG, "swingarm_angle": _DEG, "camber": _DEG,
    "body_lean": _DEG, "target_body_lean": _DEG,
    "slip_angle": _DEG, "alpha_contact": _DEG, "roll_rate": ("deg/s", 180 / math.pi, 0.0),
    "yaw_rate": ("deg/s", 180 / math.pi, 0.0), "steer_rate": ("deg/s", 180 / math.pi, 0.0),
    "p_gauge": ("bar", 1e-5, 0.0), "patch_area": ("cm^2", 1e4, 0.0), "real_contact_area": ("cm^2", 1e4, 0.0),
    "patch_length": ("mm", 1e3, 0.0), "patch_width": ("mm", 1e3, 0.0), "fork_travel": ("mm", 1e3, 0.0),
    "rear_travel": ("mm", 1e3, 0.0),
}


def _si_unit(column: str) -> str:
    """The SI unit of a vehicle channel (as held in memory)."""
    unit = _FILE_UNITS.get(column, _unit_of(column))[0]
    return {"deg": "rad", "deg/s": "rad/s", "mm": "m"}.get(unit, unit)


def _unit_of(column: str) -> tuple[str, float, float]:
    if column.startswith("T_"):
        return ("degC", 1.0, -273.15)
    si = {"Fz": "N", "Fx": "N", "Fy": "N", "Mz": "N*m", "Mx": "N*m", "My": "N*m", "omega": "rad/s", "Re": "m",
          "vx": "m/s", "speed": "m/s", "target_speed": "m/s", "friction_power": "W", "hysteresis_power": "W",
          "steer_torque": "N*m", "drive_torque": "N*m", "brake_torque_front": "N*m", "brake_torque_rear": "N*m",
          "body_lean_torque": "N*m", "t": "s",
          "ax": "m/s^2", "ay": "m/s^2"}
    if column in si:
        return (si[column], 1.0, 0.0)
    if column.startswith(("v", )):
        return ("m/s", 1.0, 0.0)
    if column in ("x", "y", "lateral_error", "station") or column.startswith("com_"):
        return ("m", 1.0, 0.0)
    return ("-", 1.0, 0.0)


#: The unit of each rider gain (`Bike.rider_gains`), for overrides given as numbers or quantities.
GAIN_UNITS = {"preview": "s", "min_preview_distance": "m", "roll": "N*m/rad", "roll_rate": "N*m*s/rad",
              "steer_rate": "N*m*s/rad", "speed": "N*m*s/m", "speed_integral": "N*m/m", "speed_preview": "s",
              "max_lean": "rad", "body_lean": "dimensionless", "max_body_lean": "rad",
              "grip_pace": "dimensionless"}


def _gains(bike: Bike, gains: dict | None) -> core.RiderGains:
    """The bike's rider gains (its file's `rider.gains`, or the defaults),
    with `gains` over them (quantities, strings with units, or SI numbers)."""
    values = bike.rider_gains.model_dump()
    for key, value in (gains or {}).items():
        if key not in GAIN_UNITS:
            raise ParameterError(f"ride: gains key '{key}': unknown; known: {', '.join(GAIN_UNITS)}")
        v = si(value, GAIN_UNITS[key], f"gains {key}")
        if not (math.isfinite(v) and v >= 0):
            raise ParameterError(f"ride: gains {key} = {value}: must be finite and not negative")
        values[key] = v
    return core.RiderGains(**values)


def speed_feedforward(bike: Bike) -> core.SpeedFeedforward:
    """What the rider knows of `bike` (`rider.rs`): the rear wheel torque
    per m/s^2 of acceleration, its mass with both wheels' spin inertia over
    their radii squared, times the rear radius; and the torque that holds
    the aero drag, per (m/s)^2."""
    wheels = bike.spec.wheels
    radius = bike.radii["rear"]
    inertial = bike.mass + sum(getattr(wheels, e).spin_inertia / bike.radii[e] ** 2 for e in ("front", "rear"))
    return core.SpeedFeedforward(torque_per_acceleration=inertial * radius,
                                 torque_per_speed_squared=0.5 * AIR_DENSITY * bike.spec.aero.drag_area * radius)


def _config(bike: Bike, mb: Multibody, maneuver: Maneuver, gains: core.RiderGains, t_air: float, t_track: float,
            record_interval: float, road_grip: float = 1.0) -> core.BikeConfig:
    from .multibody import wheels_config

    s, m = bike.spec, mb.model
    wheels = wheels_config(bike, m, core.RigidRolling(stiffness=0.0, damping=0.0, creep=0.0))
    d, a = s.drive, s.aero
    return core.BikeConfig(
        front=wheels.front, rear=wheels.rear,
        rear_frame_body=m.body("rear_frame").id,
        steer_dof=mb.dof["steer"], steer_qpos=mb.qpos["steer"],
        fork_qpos=mb.qpos["fork"], swingarm_qpos=mb.qpos["swingarm"],
        fork_dof=mb.dof["fork"], swingarm_dof=mb.dof["swingarm"],
        fork_damping=float(m.dof_damping[mb.dof["fork"]]), swingarm_damping=float(m.dof_damping[mb.dof["swingarm"]]),
        upper_body=(core.UpperBodyConfig(dof=mb.dof["body_lean"], qpos=mb.qpos["body_lean"],
                                         stiffness=float(m.jnt_stiffness[m.joint("body_lean").id]),
                                         damping=float(m.dof_damping[mb.dof["body_lean"]]))
                    if bike.upper_body is not None else None),
        drive=core.DriveConfig(gearbox_sprocket_centre=[d.gearbox_sprocket_centre[0], 0.0, d.gearbox_sprocket_centre[1]],
                               gearbox_sprocket_radius=d.gearbox_sprocket_radius,
                               rear_sprocket_radius=d.rear_sprocket_radius, max_wheel_torque=d.max_wheel_torque),
        brakes=core.BrakesConfig(front_share=s.brakes.front_share, max_wheel_torque=s.brakes.max_wheel_torque),
        aero=core.AeroConfig(drag_area=a.drag_area, lift_area=a.lift_area, air_density=AIR_DENSITY,
                             centre_of_pressure=[a.centre_of_pressure[0], 0.0, a.centre_of_pressure[1]]),
        path=core.Path(ds=maneuver.ds, x=maneuver.x.tolist(), y=maneuver.y.tolist(), speed=maneuver.speed.tolist()),
        gains=gains, speed_feedforward=speed_feedforward(bike),
        t_air=t_air, t_track=t_track, road_grip=road_grip, gravity=GRAVITY, crash_roll=CRASH_ROLL,
        max_path_error=MAX_PATH_ERROR, record_interval=record_interval,
    )


def _start_temperatures(given, t_air: float):
    """Each tire's start: a temperature in K or a TireState, front and rear."""
    from ..warmers import TireState

    if given is None:
        return {"front": t_air, "rear": t_air}
    if not isinstance(given, dict):
        given = {"front": given, "rear": given}
    if set(given) != {"front", "rear"}:
        raise ParameterError(f"ride: initial_temperature keys {sorted(given)}: give 'front' and 'rear'")
    return {end: v if isinstance(v, TireState) else si(v, "K", f"initial_temperature {end}", positive=True)
            for end, v in given.items()}


def _stepper(bike: Bike, mb: Multibody, maneuver: Maneuver, *, gains: dict | None, t_air: float, t_track: float,
             initial_temperature, ribs: int | None, thermal_dt: Quantity, record_interval: float,
             road_grip: float, probe: Quantity | None = None) -> _core.BikeStepper:
    """The core's bike on `mb` (its rider on `maneuver`, `gains` over the
    bike's) with both coupled tires (Magic Formula with relaxation, their
    thermal models from `initial_temperature`); temperatures in K."""
    starts = _start_temperatures(initial_temperature, t_air)
    configs = [_component_configs(bike.tires[end], "mf", True, True, ribs, thermal_dt, starts[end], MECHANICS_DT, probe)
               for end in ("front", "rear")]
    if not (isinstance(road_grip, (int, float)) and math.isfinite(road_grip) and 0 < road_grip <= 2):
        raise ParameterError(f"road_grip = {road_grip!r}: a factor above 0 and at most 2")
    cfg = _config(bike, mb, maneuver, _gains(bike, gains), t_air, t_track, record_interval, float(road_grip))
    try:
        return _core.BikeStepper(cfg.to_json(), configs[0][1], configs[0][2], configs[1][1], configs[1][2], 0.0)
    except ValueError as e:
        raise ParameterError(f"{bike.where}: {e}") from None


def _place(mb: Multibody, maneuver: Maneuver):
    """The bike upright on the road at the path's start, along it at its
    start speed, each wheel sunk by its static deflection and rolling."""
    bike, m, d = mb.bike, mb.model, mb.data
    sv = bike.side_view
    psi = maneuver.heading
    v0 = float(maneuver.speed[0])
    x_com, _ = bike.centre_of_mass
    front_share = (x_com - sv.rear_axle[0]) / bike.wheelbase
    sink = []
    for end, share in (("front", front_share), ("rear", 1 - front_share)):
        mf = bike.tires[end]
        k = _vertical_stiffness(mf)
        sink.append(share * bike.mass * GRAVITY / k)
    d.qpos[:] = m.qpos0
    # The rear contact at the path's start: the rear frame's origin is ahead of it by the rear axle's x.
    c, s_ = math.cos(psi), math.sin(psi)
    d.qpos[0:3] = [maneuver.x[0] - c * sv.rear_axle[0], maneuver.y[0] - s_ * sv.rear_axle[0], -float(np.mean(sink))]
    d.qpos[3:7] = [math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2)]
    d.qvel[:] = 0.0
    d.qvel[0:2] = [v0 * c, v0 * s_]
    for end, deflection in zip(("front", "rear"), sink):
        d.qvel[mb.dof[f"{end}_spin"]] = v0 / (bike.radii[end] - deflection)


def _vertical_stiffness(tire) -> float:
    from ..magic_formula import MagicFormula

    return float(MagicFormula.of_tire(tire)["VERTICAL_STIFFNESS"])


def ride(bike: Bike | str, maneuver: Maneuver, *, dt: Quantity = "1 ms", record_interval: Quantity = "10 ms",
         duration: Quantity | None = None, t_air: Quantity = "25 degC", t_track: Quantity = "35 degC",
         initial_temperature=None, ribs: int | None = None, thermal_dt: Quantity = "0.1 s",
         gains: dict | None = None, road_grip: float = 1.0, probe: Quantity | None = None,
         progress=None) -> RideResult:
    """Rides `bike` through `maneuver`: until the path ends, `duration`
    passes, or the rider crashes (a result: `crashed`, not an error).
    `initial_temperature`: both tires' (a quantity; default the air's), or
    {"front": ..., "rear": ...} of quantities or `TireState`s (`tirelab.warm`).
    `road_grip` multiplies the tires' friction (1: the road their data are
    for; a wet or dusty road less). `probe`: a needle probe's depth in both
    tires ("5 mm"; None: none); both record an infrared sensor a quarter turn
    behind the patch. `progress(t, total)` is called about every simulated
    second."""
    import time as clock

    import mujoco

    bike = Bike.load(bike) if isinstance(bike, str) else bike
    if bike.spec.model != "full":
        raise ParameterError(f"ride: {bike.name} is a benchmark bike (knife edges, no rider): ride a full bike")
    h = si(dt, "s", "dt", positive=True)
    rec = si(record_interval, "s", "record_interval", positive=True)
    ta, tt = si(t_air, "K", "t_air", positive=True), si(t_track, "K", "t_track", positive=True)
    total = (maneuver.length / max(float(np.mean(maneuver.speed)), 0.1) * 1.5 if duration is None
             else si(duration, "s", "duration", positive=True))
    mb = Multibody(bike, timestep=h, energy=True)
    stepper = _stepper(bike, mb, maneuver, gains=gains, t_air=ta, t_track=tt, initial_temperature=initial_temperature, ribs=ribs,
                       thermal_dt=thermal_dt, record_interval=rec, road_grip=road_grip, probe=probe)
    _place(mb, maneuver)
    m, d = mb.model, mb.data
    mujoco.mj_forward(m, d)
    energy0 = float(d.energy.sum())
    step1, step2, step = mujoco.mj_step1, mujoco.mj_step2, stepper.step
    xpos, xmat, xipos, cvel, subtree, qpos, qvel, qfrc, xfrc = (
        d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qfrc_applied, d.xfrc_applied)
    n = int(round(total / h))
    per_second = max(1, int(round(1.0 / h)))
    crash = None
    start = clock.perf_counter()
    bad_qacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
    for k in range(n):
        step1(m, d)
        crash = step(xpos, xmat, xipos, cvel, subtree, qpos, qvel, qfrc, xfrc, h)
        if crash is not None:
            break
        step2(m, d)
        if k % 100 == 0:
            if d.warning[bad_qacc].number > 0:  # MuJoCo reset a diverged state
                crash = (stepper.time, "the multibody diverged (MuJoCo reset its state)")
                break
            if stepper.finished:
                break
        if progress is not None and k % per_second == 0:
            progress(k * h, total)
    wall = clock.perf_counter() - start
    vehicle_raw, front_raw, rear_raw = stepper.records()
    vehicle = pd.DataFrame(vehicle_raw.reshape(-1, len(VEHICLE_CHANNELS)), columns=list(VEHICLE_CHANNELS))
    vehicle = vehicle.set_index("t", drop=False)  # t as index and as a column, as the issue names it
    _accelerations(vehicle)
    # Strokes from full extension: the fork's along its axis, the rear wheel's (small swingarm angles).
    sus, sv = bike.spec.suspension, bike.side_view
    vehicle["fork_travel"] += sus.front.reference_stroke
    vehicle["rear_travel"] = vehicle["swingarm_angle"] * float(sv.pivot[0] - sv.rear_axle[0]) + sus.rear.reference_stroke
    vehicle.attrs["units"] = {c: _si_unit(c) for c in vehicle.columns}
    tires = [RideTire(pd.DataFrame(raw.reshape(-1, len(TIRE_CHANNELS)), columns=list(TIRE_CHANNELS), index=vehicle.index),
                      bike.tires[end].spec.inflation.ambient_pressure)
             for end, raw in (("front", front_raw), ("rear", rear_raw))]
    dissipated = {e: stepper.dissipated_energy(e) for e in ("front", "rear")}
    if crash is None:  # the state after the last step, and the ledger closed on it
        step1(m, d)
        stepper.step(xpos, xmat, xipos, cvel, subtree, qpos, qvel, qfrc, xfrc, h)
    energy = (energy0, float(d.energy.sum()))
    return RideResult(bike, maneuver, vehicle, tires[0], tires[1], Crash(*crash) if crash else None, dissipated,
                      stepper.work(), energy, wall)


def _accelerations(v: pd.DataFrame):
    """Forward and lateral (left) acceleration, m/s^2, from the rear axle's velocity."""
    t = v.index.to_numpy()
    if len(t) < 3:
        v["ax"], v["ay"] = 0.0, 0.0
        return
    ax_w, ay_w = np.gradient(v["vx_world"].to_numpy(), t), np.gradient(v["vy_world"].to_numpy(), t)
    c, s = np.cos(v["heading"].to_numpy()), np.sin(v["heading"].to_numpy())
    v["ax"], v["ay"] = c * ax_w + s * ay_w, -s * ax_w + c * ay_w
