"""A data logger's recording as tirelab reads it: each channel under the
logger's own name, in SI units, with its own time base."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import LoggerError

#: Unit strings loggers write that pint reads otherwise or not at all
#: (pint's `g` is the gram, `C` the coulomb, `F` the farad), lower case.
UNIT_ALIASES = {
    "sec": "s", "secs": "s", "second": "s", "seconds": "s", "msec": "ms",
    "kph": "km/h", "kmh": "km/h", "km/hr": "km/h", "kmph": "km/h",
    "g": "g_0", "gs": "g_0", "g's": "g_0",
    "c": "degC", "°c": "degC", "degc": "degC", "deg c": "degC", "℃": "degC",
    "f": "degF", "°f": "degF", "degf": "degF", "deg f": "degF",
    "°": "degree", "º": "degree", "deg": "degree", "degs": "degree", "degrees": "degree",
    "°/s": "degree/s", "º/s": "degree/s", "deg/s": "degree/s", "deg/sec": "degree/s", "dps": "degree/s",
    "°/s²": "degree/s^2", "deg/s/s": "degree/s^2", "m/s/s": "m/s^2", "m/s²": "m/s^2", "m/sec": "m/s",
    "rpm": "rpm", "1/min": "rpm", "u/min": "rpm",
    "%": "percent", "pct": "percent",
    "": "dimensionless", "-": "dimensionless", "#": "dimensionless", "gear": "dimensionless",
    "lambda": "dimensionless", "lap": "dimensionless", "laps": "dimensionless", "count": "dimensionless",
    "mbar": "mbar", "kpa": "kPa", "hpa": "hPa", "psi": "psi", "bar": "bar",
    "mm": "mm", "cm": "cm", "km": "km", "m": "m", "ft": "ft", "mi": "mile",
    "hz": "Hz", "nm": "N*m", "n.m": "N*m", "v": "V", "mv": "mV", "a": "A", "ma": "mA",
}
#: The SI unit written for each dimensionality pint gives.
SI_NAMES = {
    "": "1", "[length]": "m", "[time]": "s", "[length] / [time]": "m/s", "[length] / [time] ** 2": "m/s^2",
    "[temperature]": "K", "[mass] / [length] / [time] ** 2": "Pa", "[mass] * [length] / [time] ** 2": "N",
    "[mass] * [length] ** 2 / [time] ** 2": "N*m", "1 / [time]": "1/s", "1 / [time] ** 2": "1/s^2",
    "[mass] * [length] ** 2 / [current] / [time] ** 3": "V", "[current]": "A", "[mass]": "kg",
}


@lru_cache(maxsize=512)
def si_of(unit: str) -> tuple[str, float, float] | None:
    """A logger's unit string -> (SI unit, factor, offset), SI = factor x value
    + offset; angles in rad (rad is dimensionless: "1/s" is rad/s, "1" rad or
    a fraction). None when neither the aliases nor pint know it."""
    from ..units import ureg

    text = unit.strip()
    name = UNIT_ALIASES.get(text.lower(), text)
    try:
        q = ureg.Quantity(1.0, name)
        zero = ureg.Quantity(0.0, name)
        one, nought = q.to_base_units(), zero.to_base_units()
    except Exception:
        return None
    dim = str(one.dimensionality) if not one.dimensionless else ""
    si = SI_NAMES.get(dim, f"{one.units:~}")
    if dim == "" and str(ureg.Quantity(1.0, name).units) in ("degree", "radian", "arcminute", "arcsecond", "turn"):
        si = "rad"
    elif dim == "1 / [time]" and any(a in str(q.units) for a in ("degree", "radian", "revolutions_per_minute", "turn")):
        si = "rad/s"
    return si, float(one.magnitude - nought.magnitude), float(nought.magnitude)


@dataclass
class Channel:
    """One logged channel: its samples in SI at times `t` (s, increasing)."""

    name: str
    t: np.ndarray
    values: np.ndarray
    #: The SI unit of `values` ("rad", "m/s", "K", ...; "1" dimensionless, "?" not known).
    unit: str
    #: The unit the logger wrote.
    logger_unit: str

    @property
    def rate(self) -> float:
        """The nominal sample rate, Hz (from the median step)."""
        return 1.0 / float(np.median(np.diff(self.t))) if len(self.t) > 1 else math.nan


@dataclass
class Log:
    """A logger file: `channels` by the logger's names (in file order), the
    file's `metadata` (venue, vehicle, date, ...) and its `format`."""

    source: str
    format: str
    channels: dict[str, Channel]
    metadata: dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> Channel:
        return self.channels[name]

    @property
    def names(self) -> list[str]:
        return list(self.channels)

    def find(self, name: str) -> Channel | None:
        """A channel by name, ignoring case, spaces, dots, dashes and underscores."""
        if name in self.channels:
            return self.channels[name]
        key = _folded(name)
        hits = [c for c in self.channels.values() if _folded(c.name) == key]
        if len(hits) > 1:
            raise LoggerError(f"{self.source}: '{name}' matches channels {', '.join(repr(c.name) for c in hits)}: "
                              "name one of them exactly in the profile")
        return hits[0] if hits else None

    def cut(self, start: float | None = None, end: float | None = None) -> "Log":
        """The samples from `start` to `end` (s, either None: the file's)."""
        lo = -math.inf if start is None else start
        hi = math.inf if end is None else end
        if not hi > lo:
            raise LoggerError(f"{self.source}: --start {start} s is not before --end {end} s")
        out = {}
        for name, c in self.channels.items():
            keep = (c.t >= lo) & (c.t <= hi)
            out[name] = Channel(name, c.t[keep], c.values[keep], c.unit, c.logger_unit)
        if not any(len(c.t) >= 2 for c in out.values()):
            raise LoggerError(f"{self.source}: no samples between {start} and {end} s")
        return Log(self.source, self.format, out, self.metadata)

    def frame(self, rate: float | None = None) -> pd.DataFrame:
        """The channels on one time base, indexed by `t` [s]: at `rate` (Hz;
        default the fastest channel's), each channel linearly interpolated
        between its samples and NaN outside them or across its missing values;
        `attrs["units"]` the SI unit of each column."""
        chans = list(self.channels.values())
        if not chans:
            return pd.DataFrame()
        t0 = min(c.t[0] for c in chans)
        t1 = max(c.t[-1] for c in chans)
        rates = [c.rate for c in chans if np.isfinite(c.rate)]
        if not rates and rate is None:
            raise LoggerError(f"{self.source}: every channel has one sample: no time base")
        rate = rate or max(rates)
        t = uniform_times(t0, t1, rate)
        cols = {}
        for c in chans:
            ok = np.isfinite(c.values)
            v = np.interp(t, c.t[ok], c.values[ok]) if ok.sum() >= 2 else np.full(len(t), np.nan)
            v[(t < c.t[0] - 1e-9) | (t > c.t[-1] + 1e-9)] = np.nan
            cols[c.name] = v
        df = pd.DataFrame(cols, index=pd.Index(t, name="t"))
        df.attrs["units"] = {c.name: c.unit for c in chans}
        return df

    def __repr__(self) -> str:
        span = [c.t for c in self.channels.values() if len(c.t)]
        d = max(s[-1] for s in span) - min(s[0] for s in span) if span else 0.0
        return f"Log({self.source!r}, {self.format}, {len(self.channels)} channels, {d:.1f} s)"


def _folded(name: str) -> str:
    return re.sub(r"[\s._\-]+", "", name).casefold()


def read_bytes(path: Path) -> bytes:
    """A logger file's bytes; failing, one line naming it."""
    try:
        return path.read_bytes()
    except OSError as e:
        raise LoggerError(f"{path}: cannot read: {e.strerror or e}") from None


def uniform_times(start: float, end: float, rate: float) -> np.ndarray:
    """Times from `start` every 1 / `rate` s up to `end` (within round-off)."""
    return start + np.arange(int(math.floor((end - start) * rate + 1e-9)) + 1) / rate


def channel(name: str, t: np.ndarray, raw: np.ndarray, logger_unit: str, where: str) -> Channel:
    """A channel from the logger's values in its unit; an unknown unit keeps
    the values as they are, unit "?" (they cannot be mapped to a role)."""
    known = si_of(logger_unit)
    raw = np.asarray(raw, dtype=float)
    if known is None:
        return Channel(name, t, raw, "?", logger_unit)
    unit, factor, offset = known
    return Channel(name, t, raw * factor + offset, unit, logger_unit)


def check_times(t: np.ndarray, where: str, rows_from: int = 0, line_of=None) -> None:
    """Times must be finite and increase: the first offending row named."""
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        r = int(bad[0])
        raise LoggerError(f"{where}: time at row {r + rows_from}{_line(line_of, r)} is not a number")
    step = np.diff(t)
    back = np.flatnonzero(step <= 0)
    if back.size:
        r = int(back[0]) + 1
        what = "goes backwards" if step[r - 1] < 0 else "repeats"
        raise LoggerError(f"{where}: time {what} at row {r + rows_from}{_line(line_of, r)} "
                          f"({t[r - 1]:.6g} s, then {t[r]:.6g} s)")


def _line(line_of, row: int) -> str:
    return f" (line {line_of(row)})" if line_of is not None else ""
