"""From a logger's channels to both tires' inputs: the quasi-steady
estimator (a point-mass bike, `tirelab.maneuvers`' assumptions, with the
logged lean as camber and the slips of the tire's Magic Formula), or the
replay of the logged speed and lean (or GPS path) by the multibody bike and
its rider."""

from __future__ import annotations

import math

import numpy as np

from ..errors import LoggerError
from .profiles import Mapped

#: The speed derivative's smoothing window (Savitzky-Golay, quadratic), s:
#: logged speed carries its sensor's noise and steps.
SMOOTHING = 0.5
#: Below this speed a row cannot be ridden or slipped, m/s.
MIN_SPEED = 1.0


def lateral_acceleration(mapped: Mapped, crown_radius: float = 0.0, cg_height: float = 1.0) -> np.ndarray:
    """The ground-plane lateral acceleration (positive left), m/s^2: the one
    the logged lean holds (`vehicle.maneuvers.lean_acceleration`, with the
    crown's offset); else the logged lateral acceleration; else speed times
    yaw rate. The lean is taken first: a bike's lean sensor is its most
    common and least noisy lateral channel; a rider hanging off makes the
    bike lean less than the turn needs (`lean_disagreement` says by how much)."""
    from ..vehicle.maneuvers import lean_acceleration

    if "lean" in mapped:
        return lean_acceleration(mapped["lean"], crown_radius, cg_height)
    if "lateral_acceleration" in mapped:
        return mapped["lateral_acceleration"]
    return mapped["speed"] * mapped["yaw_rate"]


def lean_disagreement(mapped: Mapped, crown_radius: float, cg_height: float) -> float | None:
    """The rms difference (m/s^2) between the lateral acceleration the lean
    holds and the logged one (ground plane), over the rows at speed, when
    both are logged: a rider hanging off, or a lateral channel that is not
    the ground plane's, shows here."""
    from ..vehicle.maneuvers import lean_acceleration

    if "lean" not in mapped or "lateral_acceleration" not in mapped:
        return None
    moving = mapped["speed"] > 5.0
    if not moving.any():
        return None
    d = lean_acceleration(mapped["lean"], crown_radius, cg_height) - mapped["lateral_acceleration"]
    return float(np.sqrt(np.mean(d[moving] ** 2)))


def lean_from(mapped: Mapped, a_y: np.ndarray, crown_radius: float, cg_height: float) -> np.ndarray:
    """The lean (positive right): the logged one, or the one that holds `a_y`."""
    from ..vehicle.maneuvers import acceleration_lean

    return mapped["lean"] if "lean" in mapped else acceleration_lean(a_y, crown_radius, cg_height)


def longitudinal_acceleration(mapped: Mapped) -> np.ndarray:
    """The logged one, or the smoothed derivative of the speed."""
    if "longitudinal_acceleration" in mapped:
        return mapped["longitudinal_acceleration"]
    from scipy.signal import savgol_filter

    t, v = mapped.t, mapped["speed"]
    dt = float(np.median(np.diff(t)))
    window = max(5, int(round(SMOOTHING / dt)) | 1)
    if window >= len(v):
        return np.gradient(v, t)
    return savgol_filter(v, window, 2, deriv=1, delta=dt)


def _checked_speed(mapped: Mapped) -> np.ndarray:
    v = mapped["speed"]
    slow = np.flatnonzero(v < MIN_SPEED)
    if slow.size:
        t = mapped.t
        # the first stretch below the speed, for the message
        i = int(slow[0])
        j = i
        while j + 1 < len(v) and v[j + 1] < MIN_SPEED:
            j += 1
        raise LoggerError(f"{mapped.match.log.source}: channel '{mapped.match.found['speed']}' (speed) is below "
                          f"{MIN_SPEED:g} m/s from {t[i]:.2f} to {t[j]:.2f} s: the tire inputs need the bike rolling "
                          "(cut the log with --start/--end)")
    return v


def temperatures(mapped: Mapped, t_air: float, t_track: float) -> tuple[np.ndarray, np.ndarray]:
    n = len(mapped.t)
    air = mapped["T_air"] if "T_air" in mapped else np.full(n, t_air)
    track = mapped["T_track"] if "T_track" in mapped else np.full(n, t_track)
    return air, track


def quasi_steady(mapped: Mapped, *, bike=None, tires: dict | None = None, t_air: float = 298.15,
                 t_track: float = 308.15) -> dict:
    """Both tires' `Telemetry` from the logged motion: `bike` a
    `tirelab.vehicle.Bike` (its mass, centre of mass, wheelbase, drag, brake
    split and tires) or None (the point-mass defaults of
    `tirelab.maneuvers.Motorcycle` and its tires, or `tires`); the air and
    track temperature the logged ones or these (K). Each tire's `notes`
    name the rows whose forces are beyond its grip."""
    from .. import maneuvers as qs

    mapped.match.require(("speed",), ("lean", "lateral_acceleration", "yaw_rate"))
    moto = qs.Motorcycle.of_bike(bike) if bike is not None else qs.Motorcycle()
    tires = tires or qs.default_tires(dict(bike.tires) if bike is not None else None)
    crown = 0.5 * (tires["front"].spec.geometry.crown_radius + tires["rear"].spec.geometry.crown_radius)
    height = moto.cg_height
    v = _checked_speed(mapped)
    a_y = lateral_acceleration(mapped, crown, height)
    lean = lean_from(mapped, a_y, crown, height)
    a_x = longitudinal_acceleration(mapped)
    air, track = temperatures(mapped, t_air, t_track)
    t = mapped.t - mapped.t[0]
    return qs._tires_from_motion(moto, tires, t, v, a_y, a_x, qs.Conditions(), camber=lean, slips="mf",
                                 t_air=air, t_track=track, source=f"estimated from {mapped.match.log.source}")


def trace(mapped: Mapped, bike=None):
    """The logged speed and lean as the trace `tirelab.vehicle.maneuvers.replay` rides
    (a DataFrame of t, speed, lean); without a lean channel, the lean that
    holds the logged lateral acceleration (or v r) on `bike`'s crown, the
    one `replay(bike=)` turns back into that acceleration."""
    import pandas as pd

    from ..vehicle.maneuvers import crown_and_height

    mapped.match.require(("speed",), ("lean", "lateral_acceleration", "yaw_rate"))
    v = _checked_speed(mapped)
    crown, height = crown_and_height(bike)
    lean = lean_from(mapped, lateral_acceleration(mapped, crown, height), crown, height)
    return pd.DataFrame({"t": mapped.t - mapped.t[0], "speed": v, "lean": lean})


def gps_path(mapped: Mapped) -> tuple[np.ndarray, np.ndarray]:
    """The GPS track as x east, y north (m): equirectangular about the
    track's mean latitude (over 3 km north-south at 45 deg the east-west
    scale is then off by at most 1.2e-4, against 4.7e-4 about an end)."""
    mapped.match.require(("latitude",), ("longitude",))
    lat, lon = mapped["latitude"], mapped["longitude"]
    r = 6371008.8  # mean Earth radius, m (IUGG)
    return r * math.cos(float(np.mean(lat))) * (lon - lon[0]), r * (lat - lat[0])


def gps_maneuver(mapped: Mapped):
    """The line of the GPS fixes and the logged speed along it, for the rider
    to follow (`vehicle.maneuvers.follow`)."""
    from ..vehicle.maneuvers import follow

    v = _checked_speed(mapped)
    x, y = gps_path(mapped)
    return follow(x, y, v, name=f"GPS path of {mapped.match.log.source}")
