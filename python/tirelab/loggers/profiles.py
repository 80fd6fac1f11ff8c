"""Channel profiles: which logger channel plays which part (speed, lean,
accelerations, ...), with the logger's sign conventions. Shipped for the
common loggers (`data/loggers/*.yaml`), extended by the user's own YAML
(`extends: aim`, then the roles it changes)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from ..errors import LoggerError
from .log import Log, channel, si_of, uniform_times

#: Each role: its SI unit and what positive means in tirelab (ISO 8855: x
#: forward, y left, z up; docs/conventions.md). A profile's `sign: -1` says
#: the logger counts the other way.
ROLES: dict[str, tuple[str, str]] = {
    "speed": ("m/s", "forward speed over the ground"),
    "lean": ("rad", "lean (roll) angle of the bike, positive leaning right"),
    "lateral_acceleration": ("m/s^2", "lateral acceleration in the ground plane (GPS or corrected), positive to the left"),
    "longitudinal_acceleration": ("m/s^2", "longitudinal acceleration, positive speeding up"),
    "yaw_rate": ("rad/s", "yaw rate, positive turning left"),
    "wheel_speed_front": ("m/s", "front wheel speed"),
    "wheel_speed_rear": ("m/s", "rear wheel speed"),
    "throttle": ("1", "throttle opening, 0 to 1"),
    "brake_pressure_front": ("Pa", "front brake pressure"),
    "brake_pressure_rear": ("Pa", "rear brake pressure"),
    "latitude": ("rad", "GPS latitude"),
    "longitude": ("rad", "GPS longitude"),
    "T_air": ("K", "air temperature"),
    "T_track": ("K", "track surface temperature"),
}
#: Samples further apart than this many nominal steps are a gap.
GAP_STEPS = 1.5
#: The longest gap filled by interpolation unless told otherwise, s.
MAX_GAP = 0.5


@dataclass(frozen=True)
class Role:
    names: tuple[str, ...]
    sign: float = 1.0
    #: The unit of a channel the file gives without one.
    unit: str | None = None


@dataclass(frozen=True)
class Profile:
    name: str
    description: str
    roles: dict[str, Role]
    source: str

    @classmethod
    def load(cls, name_or_path: str | Path, _chain: tuple[Path, ...] = ()) -> "Profile":
        """A shipped profile by name (`aim`, `motec`, `2d`, `tirelab`) or a YAML file."""
        path = _profile_path(name_or_path)
        if path.resolve() in _chain:
            raise LoggerError(f"{path}: extends itself (through {' -> '.join(p.name for p in _chain)})")
        _chain = (*_chain, path.resolve())
        where = str(path)
        try:
            raw = yaml.safe_load(path.read_text(encoding="utf-8"))
        except OSError as e:
            raise LoggerError(f"{where}: cannot read: {e.strerror or e}") from None
        except yaml.YAMLError as e:
            raise LoggerError(f"{where}: not YAML: {' '.join(str(e).split())}") from None
        if not isinstance(raw, dict):
            raise LoggerError(f"{where}: a profile is a mapping with 'name' and 'channels'")
        unknown = set(raw) - {"name", "description", "source", "extends", "channels"}
        if unknown:
            raise LoggerError(f"{where}: unknown key '{sorted(unknown)[0]}' (keys: name, description, source, extends, channels)")
        roles: dict[str, Role] = {}
        if raw.get("extends") is not None:
            parent = str(raw["extends"])
            shipped = Path(parent).suffix == "" and not (path.parent / parent).exists()
            roles.update(cls.load(parent if shipped else path.parent / parent, _chain).roles)
        channels = raw.get("channels")
        if not isinstance(channels, dict) or (not channels and not roles):
            raise LoggerError(f"{where}: 'channels' must map roles ({', '.join(ROLES)}) to channel names")
        for role, spec in channels.items():
            key = f"channels.{role}"
            if role not in ROLES:
                raise LoggerError(f"{where}: {key}: unknown role (roles: {', '.join(ROLES)})")
            if isinstance(spec, (str, list)):
                spec = {"names": spec}
            if not isinstance(spec, dict) or "names" not in spec:
                raise LoggerError(f"{where}: {key}: give 'names' (a channel name or a list of them)")
            bad = set(spec) - {"names", "sign", "unit"}
            if bad:
                raise LoggerError(f"{where}: {key}.{sorted(bad)[0]}: unknown key (names, sign, unit)")
            names = [spec["names"]] if isinstance(spec["names"], str) else spec["names"]
            if not isinstance(names, list) or not names or not all(isinstance(n, str) and n.strip() for n in names):
                raise LoggerError(f"{where}: {key}.names: a channel name or a non-empty list of names")
            sign = spec.get("sign", 1)
            if isinstance(sign, bool) or sign not in (1, -1):
                raise LoggerError(f"{where}: {key}.sign: {sign!r}: 1 (tirelab's sense: {ROLES[role][1]}) or -1")
            unit = spec.get("unit")
            if unit is not None:
                known = si_of(str(unit))
                if known is None or known[0] != ROLES[role][0]:
                    raise LoggerError(f"{where}: {key}.unit: '{unit}' is not a unit of {ROLES[role][0]}")
            roles[role] = Role(tuple(n.strip() for n in names), float(sign), None if unit is None else str(unit))
        return cls(str(raw.get("name", path.stem)), str(raw.get("description", "")), roles, where)

    def match(self, log: Log) -> "Match":
        """Which channel of `log` plays each role: the first of the role's
        names found, ignoring case, spaces and underscores."""
        found, missing = {}, []
        for role, spec in self.roles.items():
            hit = next((c for c in (log.find(n) for n in spec.names) if c is not None), None)
            if hit is None:
                missing.append(role)
            else:
                found[role] = hit.name
        return Match(self, log, found, missing)


@dataclass
class Gap:
    channel: str
    role: str
    start: float
    end: float

    def __str__(self) -> str:
        return f"'{self.channel}' ({self.role}) from {self.start:.2f} to {self.end:.2f} s ({self.end - self.start:.2f} s)"


@dataclass
class Match:
    profile: Profile
    log: Log
    found: dict[str, str]
    missing: list[str]

    def describe(self) -> list[str]:
        """One line per role: what it was found as, or that it is missing."""
        lines = []
        for role in self.profile.roles:
            if role in self.found:
                c = self.log[self.found[role]]
                flip = ", sign flipped" if self.profile.roles[role].sign < 0 else ""
                lines.append(f"{role:<26} <- '{c.name}' [{c.logger_unit or '-'}], {c.rate:.4g} Hz{flip}")
            else:
                names = ", ".join(f"'{n}'" for n in self.profile.roles[role].names)
                lines.append(f"{role:<26} missing (looked for {names})")
        return lines

    def require(self, *groups: tuple[str, ...]) -> None:
        """Each group: at least one of its roles found; else an error that
        names what was looked for and the channels the file has."""
        for group in groups:
            if not any(r in self.found for r in group):
                wanted = "; ".join(f"{r}: {', '.join(repr(n) for n in self.profile.roles[r].names)}"
                                   if r in self.profile.roles else f"{r}: not in the profile" for r in group)
                have = ", ".join(f"'{n}'" for n in self.log.names[:20]) + (" ..." if len(self.log.names) > 20 else "")
                what = " or ".join(group)
                raise LoggerError(f"{self.log.source}: profile '{self.profile.name}' finds no {what} channel "
                                  f"(looked for {wanted}; the file has {have})")

    def series(self, rate: float | None = None, max_gap: float = MAX_GAP) -> "Mapped":
        """The found roles on one uniform time base, SI and tirelab's signs:
        over the time all of them cover; gaps up to `max_gap` (s) linearly
        interpolated and reported, longer ones refused with their time range."""
        if not self.found:
            have = ", ".join(f"'{n}'" for n in self.log.names[:20])
            raise LoggerError(f"{self.log.source}: profile '{self.profile.name}' maps no channel of the file "
                              f"(the file has {have})")
        chans = {role: self.log[name] for role, name in self.found.items()}
        for role, c in chans.items():
            want = ROLES[role][0]
            unit = c.unit
            if unit == "1" and not c.logger_unit.strip() and self.profile.roles[role].unit is not None:
                c = chans[role] = channel(c.name, c.t, c.values, self.profile.roles[role].unit, self.log.source)
                unit = c.unit
            if unit != want:
                if c.logger_unit.strip():
                    raise LoggerError(f"{self.log.source}: channel '{c.name}' ({role}): its unit '{c.logger_unit}' is "
                                      f"not a unit of {want}: not a {role} channel (name another in profile "
                                      f"'{self.profile.name}', channels.{role}.names)")
                raise LoggerError(f"{self.log.source}: channel '{c.name}' ({role}) has no unit: give it in profile "
                                  f"'{self.profile.name}' (channels.{role}.unit, a unit of {want})")
        gaps = []
        start = max(float(c.t[np.isfinite(c.values)][0]) if np.isfinite(c.values).any() else math.inf
                    for c in chans.values())
        end = min(float(c.t[np.isfinite(c.values)][-1]) if np.isfinite(c.values).any() else -math.inf
                  for c in chans.values())
        for role, c in chans.items():
            if not np.isfinite(c.values).any():
                raise LoggerError(f"{self.log.source}: channel '{c.name}' ({role}) holds no number")
        if not end > start:
            raise LoggerError(f"{self.log.source}: the channels {', '.join(repr(c.name) for c in chans.values())} "
                              "share no stretch of time")
        rate = rate or max(c.rate for c in chans.values())
        t = uniform_times(start, end, rate)
        values = {}
        for role, c in chans.items():
            ok = np.isfinite(c.values)
            tt, vv = c.t[ok], c.values[ok]
            step = 1.0 / c.rate
            jumps = np.flatnonzero(np.diff(tt) > GAP_STEPS * step)
            for j in jumps:
                a, b = float(tt[j]), float(tt[j + 1])
                if b < start or a > end:
                    continue
                gap = Gap(c.name, role, a, b)
                if b - a > max_gap:
                    raise LoggerError(f"{self.log.source}: channel {gap}: longer than the {max_gap:g} s a gap may "
                                      "be filled (--max-gap)")
                gaps.append(gap)
            values[role] = self.profile.roles[role].sign * np.interp(t, tt, vv)
        mapped = Mapped(self, t, values, gaps)
        mapped.signs = check_signs(mapped)
        return mapped


@dataclass
class Mapped:
    """The found roles, SI and tirelab's signs, on the uniform times `t`."""

    match: Match
    t: np.ndarray
    values: dict[str, np.ndarray]
    gaps: list[Gap] = field(default_factory=list)
    #: What the sign check found (or why it could not check).
    signs: str = ""

    def __contains__(self, role: str) -> bool:
        return role in self.values

    def __getitem__(self, role: str) -> np.ndarray:
        return self.values[role]

    def gap_report(self) -> list[str]:
        """One line per stretch of time with a gap, naming its channels."""
        spans: dict[tuple[float, float], list[str]] = {}
        for g in self.gaps:
            spans.setdefault((round(g.start, 6), round(g.end, 6)), []).append(f"'{g.channel}'")
        return [f"{a:.2f} to {b:.2f} s ({b - a:.2f} s): {', '.join(names)}" for (a, b), names in sorted(spans.items())]


#: The sign check: rows count where the bike is clearly cornering by a
#: channel (beyond these), at speed; a pair of channels disagrees when their
#: signs differ on more than DISAGREE of at least SIGN_ROWS such rows.
CLEAR = {"lean": math.radians(10), "lateral_acceleration": 2.0, "yaw_rate": 0.1}
SIGN_MIN_SPEED = 5.0
SIGN_ROWS = 20
DISAGREE = 0.8


def gps_yaw_rate(mapped: "Mapped") -> np.ndarray | None:
    """The yaw rate the GPS track gives (its heading's rate, rad/s, positive
    turning left), where latitude and longitude are mapped: a sign reference
    no profile can flip."""
    if "latitude" not in mapped or "longitude" not in mapped:
        return None
    lat, lon = mapped["latitude"], mapped["longitude"]
    x = np.cos(np.mean(lat)) * (lon - lon[0])
    y = lat - lat[0]
    heading = np.unwrap(np.arctan2(np.gradient(y), np.gradient(x)))
    return np.gradient(heading, mapped.t)


def check_signs(mapped: "Mapped") -> str:
    """Lean, lateral acceleration and yaw rate must agree with each other and
    with the GPS track's turning, where it is logged: in tirelab's signs a
    left turn has lean < 0, lateral acceleration > 0 and yaw rate > 0. A
    channel that disagrees with the others, or one of a disagreeing pair, is
    named, with the profile key that flips it. Returns what was checked, or
    why nothing could be."""
    turning = {"lean": -1.0, "lateral_acceleration": 1.0, "yaw_rate": 1.0, "GPS track": 1.0}
    values = {r: mapped[r] for r in ("lean", "lateral_acceleration", "yaw_rate") if r in mapped}
    if (gps := gps_yaw_rate(mapped)) is not None:
        values["GPS track"] = gps
    have = list(values)
    if len(have) < 2:
        return (f"signs not checked: {' '.join(have) or 'no lateral channel'} alone (a lean, lateral acceleration, "
                "yaw rate or GPS position channel would check it)")
    moving = mapped["speed"] > SIGN_MIN_SPEED if "speed" in mapped else np.ones(len(mapped.t), bool)
    clear = {**CLEAR, "GPS track": CLEAR["yaw_rate"]}
    verdict = {}
    for i, a in enumerate(have):
        for b in have[i + 1:]:
            rows = moving & (np.abs(values[a]) > clear[a]) & (np.abs(values[b]) > clear[b])
            if rows.sum() < SIGN_ROWS:
                continue
            differ = np.mean(np.sign(turning[a] * values[a][rows]) != np.sign(turning[b] * values[b][rows]))
            verdict[(a, b)] = (float(differ), int(rows.sum()))
    if not verdict:
        return f"signs not checked: fewer than {SIGN_ROWS} rows of clear cornering"
    bad = {pair: v for pair, v in verdict.items() if v[0] > DISAGREE}
    checked = ", ".join(have)
    if not bad:
        return f"signs agree: {checked}"
    m = mapped.match
    name = {r: f"'{m.found[r]}' ({r})" if r in m.found else "the GPS track" for r in have}
    for r in have:
        against = [p for p in bad if r in p]
        mine = [p for p in verdict if r in p]
        others = [p for p in verdict if r not in p]
        alone_against_gps = "GPS track" in have and len(have) == 2 and r != "GPS track"  # the track's turning cannot be flipped
        if against and len(against) == len(mine) and (alone_against_gps or (
                others and all(verdict[p][0] < 1 - DISAGREE for p in others))):
            share, rows = max(verdict[p] for p in against)
            if r == "GPS track":
                raise LoggerError(f"{m.log.source}: the GPS track turns the other way than {', '.join(have[:-1])} on "
                                  f"{100 * share:.0f} % of {rows} cornering rows: latitude and longitude swapped?")
            raise LoggerError(f"{m.log.source}: channel {name[r]} looks flipped: its sign disagrees with "
                              f"{'the GPS track' if alone_against_gps else 'the other cornering channels'} on "
                              f"{100 * share:.0f} % of {rows} cornering rows "
                              f"(flip it with sign: -1 under channels.{r} of profile '{m.profile.name}')")
    (a, b), (share, rows) = max(bad.items(), key=lambda kv: kv[1][0])
    third = [r for r in ("lean", "lateral_acceleration", "yaw_rate") if r not in (a, b)]
    hint = f"a {third[0]} or GPS channel would tell which; " if len(have) == 2 else ""
    raise LoggerError(f"{m.log.source}: {name[a]} and {name[b]} disagree in sign on {100 * share:.0f} % of "
                      f"{rows} cornering rows: one of them looks flipped (a left turn has lean < 0, lateral "
                      f"acceleration > 0, yaw rate > 0; {hint}flip it with sign: -1 in profile '{m.profile.name}')")


def _profile_path(name_or_path) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.parent != Path("."):
        if not p.is_file():
            raise LoggerError(f"{p}: no such profile file")
        return p
    shipped = Path(str(resources.files("tirelab") / "data" / "loggers" / f"{p.name}.yaml"))
    if not shipped.is_file():
        raise LoggerError(f"profile '{p.name}': not shipped ({', '.join(shipped_profiles())}) and not a YAML file")
    return shipped


def shipped_profiles() -> list[str]:
    folder = Path(str(resources.files("tirelab") / "data" / "loggers"))
    return sorted(p.stem for p in folder.glob("*.yaml"))
