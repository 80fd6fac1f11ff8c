"""Data-logger files in: MoTeC `.ld`, AiM `.xrk`/`.xrz` and the CSV exports
of MoTeC i2, AiM Race Studio and 2D; channel profiles that say which
channel is speed, lean, ...; and from them both tires' inputs.

>>> from tirelab import loggers
>>> log = loggers.read("session.csv")                 # a Log: channels by the logger's names, SI
>>> inputs = loggers.tire_inputs(log, "aim", bike="pre_moto3")   # {"front", "rear": Telemetry}
"""

from __future__ import annotations

from pathlib import Path

from ..errors import LoggerError
from .log import Channel, Log
from .profiles import MAX_GAP, ROLES, Mapped, Match, Profile, shipped_profiles

__all__ = ["Channel", "Log", "Profile", "Match", "Mapped", "ROLES", "read", "map_channels", "tire_inputs",
           "shipped_profiles", "SUFFIXES"]

#: What each reader takes, by file suffix.
SUFFIXES = {".csv": "csv", ".txt": "csv", ".tsv": "csv", ".ld": "motec-ld", ".xrk": "aim-xrk", ".xrz": "aim-xrk"}


def read(path: str | Path, *, encoding: str | None = None) -> Log:
    """A logger file, by its suffix (SUFFIXES); `encoding` for a CSV export
    whose encoding is not found by itself."""
    path = Path(path)
    if not path.is_file():
        raise LoggerError(f"{path}: no such logger file")
    kind = SUFFIXES.get(path.suffix.lower())
    if kind == "csv":
        from . import csv_export

        return csv_export.read(path, encoding=encoding)
    if kind == "motec-ld":
        from . import motec_ld

        return motec_ld.read(path)
    if kind == "aim-xrk":
        from . import aim_xrk

        return aim_xrk.read(path)
    raise LoggerError(f"{path}: unknown logger file type '{path.suffix}' (read: {', '.join(SUFFIXES)})")


def map_channels(log: Log, profile: str | Path | Profile, *, start: float | None = None, end: float | None = None,
                 max_gap: float = MAX_GAP, rate: float | None = None) -> Mapped:
    """The profile's roles found in `log`, on one time base (`rate` Hz,
    default the fastest mapped channel's), cut to [start, end] s, gaps up to
    `max_gap` s filled and reported, and the lean, lateral acceleration and
    yaw rate checked to agree in sign."""
    prof = profile if isinstance(profile, Profile) else Profile.load(profile)
    if start is not None or end is not None:
        log = log.cut(start, end)
    return prof.match(log).series(rate=rate, max_gap=max_gap)


def tire_inputs(log: Log | str | Path, profile: str | Path | Profile, *, bike=None, tires: dict | None = None,
                t_air=298.15, t_track=308.15, **mapping) -> dict:
    """Both tires' inputs from a logger file by the quasi-steady estimator
    (`estimate.quasi_steady`): {"front", "rear": Telemetry}. `bike` a
    shipped bike name, file or `Bike`; `t_air`, `t_track` (K, or quantities)
    where the log has none; `mapping` as `map_channels` takes it."""
    from ..units import si
    from . import estimate

    if not isinstance(log, Log):
        log = read(log)
    if isinstance(bike, (str, Path)):
        from ..vehicle import Bike

        bike = Bike.load(str(bike))
    mapped = map_channels(log, profile, **mapping)
    return estimate.quasi_steady(mapped, bike=bike, tires=tires, t_air=si(t_air, "K", "t_air", positive=True),
                                 t_track=si(t_track, "K", "t_track", positive=True))
