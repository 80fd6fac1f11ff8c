"""A study as data: a base ride (bike, tires, maneuver, weather, start,
rider) and factors named by dotted paths into it, expanded by a design
into cases; each case resolves to the ride it runs.

    name: fork_angle
    base:
      bike: pre_moto3
      maneuver: {kind: slalom, line: tight, cones: 30}
      weather: {T_air: 25 degC, T_track: 35 degC}
    factors:
      bike.geometry.caster_angle: [19.8 deg, 24.8 deg]
      maneuver.line: [tight, wide]
    design: factorial            # or {cases: [...]}, {latin_hypercube: ...}, {sobol: ...},
                                 # {optimize: ...}: the designs module

A factor path is `bike` (a whole bike: shipped name or YAML path, relative
to the study file), `bike.KEY` (a dotted key of the bike file, e.g.
`bike.geometry.caster_angle`, `bike.geometry.swingarm_length`, or their
aliases `bike.fork.angle`, `bike.fork.offset`, `bike.swingarm.length`,
`bike.swingarm.pivot_height`),
`tires.front` or `tires.rear` (a whole tire), `tires.front.KEY`,
`tires.rear.KEY` or `tires.both.KEY` (a key of the tire file, e.g.
`tires.rear.inflation.pressure`), `maneuver.ARG` (an argument of the
maneuver's function, or `maneuver.kind`), `weather.` T_air, T_track or
road_grip, `start.` kind (cold or warmers), temperature, duration or wait,
or `rider.GAIN`. Every case is resolved, and its bike, tires and maneuver
built, before any run starts: a bad path or value is a one-line error
naming the study file and the key.

A case's key hashes what it rides: the bike's and both tires' parameter
sets as built (their files' contents, `base:` chains merged, overrides
applied), the maneuver's path and speeds, the weather, start and rider, and
the build of tirelab that rides it (its Python sources and compiled core):
an edited bike file or a new build is not a cache hit.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..errors import ParameterError
from . import designs

#: The shipped studies.
SHIPPED = Path(__file__).resolve().parents[1] / "data" / "studies"
#: The maneuvers a study may ride, by `kind`.
MANEUVERS = ("slalom", "steady_turn", "straight", "lane_change", "lap")
#: What each root of a factor path changes.
ROOTS = ("bike", "tires.front", "tires.rear", "tires.both", "maneuver", "weather", "start", "rider")
#: The roots that are factors on their own (a whole bike or tire).
LEAVES = ("bike", "tires.front", "tires.rear")
WEATHER_KEYS = ("T_air", "T_track", "road_grip")
#: The setup's names a race engineer uses, for the bike file's keys.
BIKE_ALIASES = {"fork.angle": "geometry.caster_angle", "fork.offset": "geometry.fork_offset",
                "swingarm.length": "geometry.swingarm_length", "swingarm.pivot_height": "geometry.pivot_height"}
START_KEYS = ("kind", "temperature", "duration", "wait")
DEFAULT_BASE = {
    "bike": "pre_moto3",
    "maneuver": {"kind": "slalom"},
    "weather": {"T_air": "25 degC", "T_track": "35 degC", "road_grip": 1.0},
    "start": {"kind": "cold"},
    "rider": {},
    "tires": {"front": {}, "rear": {}},
}


def version() -> str:
    from .. import __version__

    return __version__


@functools.cache
def build_fingerprint() -> str:
    """A hash of the tirelab that rides: its Python sources and compiled core."""
    from .. import _core

    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted([*root.rglob("*.py"), Path(_core.__file__)]):
        h.update(path.relative_to(root).as_posix().encode() if path.is_relative_to(root) else path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class Case:
    """One run of a study: the factor values that make it, the whole
    resolved ride (the base with them applied) and its key (module
    docstring)."""

    values: dict
    resolved: dict
    key: str


@dataclass
class Study:
    name: str
    base: dict
    factors: dict[str, list]
    cases: list[Case]
    design: designs.Design
    where: str = "<study>"
    description: str = ""
    #: The study as its file gives it.
    raw: dict = field(default_factory=dict)

    @property
    def default_folder(self) -> Path:
        """Where its results go unless told: `NAME-results/` beside its file."""
        where = Path(self.where)
        return (where.parent if where.suffix else Path(".")) / f"{self.name}-results"

    def run(self, folder: str | Path | None = None, *, workers: int | None = None, dask: str | None = None,
            progress=None, ride=None):
        """Ride every case not yet stored (`runner.run`); the study's table."""
        from .runner import run

        return run(self, self.default_folder if folder is None else folder, workers=workers, dask=dask,
                   progress=progress, ride=ride)

    def sobol_indices(self, table, metric: str):
        """The Sobol indices of `metric` (a column of the table of this
        Sobol design), `sensitivity.sobol_indices`."""
        from .sensitivity import sobol_indices

        return sobol_indices(self.design, table, metric)

    @classmethod
    def load(cls, path: str | Path) -> "Study":
        """A study file, or a shipped study by name (`names()`)."""
        path = Path(path)
        shipped = SHIPPED / f"{path.name}.yaml"
        if not path.is_file() and not path.suffix and len(path.parts) == 1 and shipped.is_file():
            path = shipped
        if not path.is_file():
            raise ParameterError(f"{path}: no such study file (shipped: {', '.join(cls.names())})")
        try:
            raw = yaml.safe_load(path.read_text())
        except yaml.YAMLError as e:
            raise ParameterError(f"{path}: not YAML ({str(e).splitlines()[0]})") from None
        return cls.from_dict(raw, where=str(path))

    @staticmethod
    def names() -> list[str]:
        """The shipped studies."""
        return sorted(p.stem for p in SHIPPED.glob("*.yaml"))

    @classmethod
    def from_dict(cls, raw, *, where: str = "<study>") -> "Study":
        if not isinstance(raw, dict):
            raise ParameterError(f"{where}: a study is a mapping (name, base, factors, design)")
        unknown = set(raw) - {"name", "description", "base", "factors", "design"}
        if unknown:
            raise ParameterError(f"{where}: key '{sorted(unknown)[0]}': unknown (name, description, base, factors, design)")
        name = raw.get("name")
        if not isinstance(name, str) or not name.strip():
            raise ParameterError(f"{where}: key 'name': a study needs a name")
        base = _merged_base(raw.get("base") or {}, where)
        factors = raw.get("factors") or {}
        if not isinstance(factors, dict):
            raise ParameterError(f"{where}: key 'factors': a mapping of dotted paths to lists of values")
        for path, values in factors.items():
            _check_path(path, where, f"factors.{path}")
            same = [p for p in factors if p != path and _target(p) == _target(path)]
            if same:
                raise ParameterError(f"{where}: key 'factors.{path}': the same setting as 'factors.{same[0]}'")
            if not isinstance(values, list) or not values:
                raise ParameterError(f"{where}: key 'factors.{path}': a non-empty list of values")
        the_design = designs.design(raw.get("design", "factorial"), factors, where,
                                    lambda path, key: _check_path(path, where, key),
                                    lambda name, key: _check_metric(name, where, key, base))
        memo: dict = {}
        cases = [case(base, v, where, memo) for v in the_design.values]
        if the_design.kind == "optimize":  # no cases yet: every range's ends and every choice checked now
            for v in _corners(the_design):
                case(base, v, where, memo)
        keys = [c.key for c in cases]
        if len(set(keys)) < len(keys) and the_design.kind != "sobol":  # Saltelli's matrices may repeat a point
            i = next(i for i, k in enumerate(keys) if keys.index(k) < i)
            raise ParameterError(f"{where}: key 'design': cases {keys.index(keys[i])} and {i} ride the same "
                                 f"({cases[i].values})")
        return cls(name=name, base=base, factors=factors, cases=cases, design=the_design, where=where,
                   description=str(raw.get("description", "")), raw=copy.deepcopy(raw))


def case(base: dict, values: dict, where: str, memo: dict | None = None) -> Case:
    """The case of `values` (factor path: value) over the resolved `base`
    of the study file at `where`: resolved, built (a case that cannot ride
    is refused here) and keyed."""
    v = {path: _plain(value, where, path) for path, value in values.items()}
    resolved = copy.deepcopy(base)
    for path, value in v.items():
        _apply(resolved, path, value)
    _locate(resolved, Path(where).parent if Path(where).suffix else Path("."))
    return Case(values=v, resolved=resolved, key=_key(resolved, where, label(v), {} if memo is None else memo))


def _corners(d: designs.Design) -> list[dict]:
    """An optimization's space one factor at a time: each range's ends and
    each choice, the other factors at their first."""
    first = {**{r.path: r.value(r.low) for r in d.ranges}, **{p: c[0] for p, c in d.choices.items()}}
    out = [first]
    for r in d.ranges:
        out.append({**first, r.path: r.value(r.high)})
    for path, choices in d.choices.items():
        out += [{**first, path: c} for c in choices[1:]]
    return out


def _check_metric(name, where: str, key: str, base: dict) -> None:
    from .runner import metric_names

    names = metric_names(laps=base["maneuver"]["kind"] == "lap")
    if name not in names:
        close = [n for n in names if str(name).split("[")[0] in n][:3]
        hint = f" (did you mean {', '.join(close)}?)" if close else " (the columns of a study's table: tirelab.study.runner.metric_names())"
        raise ParameterError(f"{where}: key '{key}': {name!r} is no metric{hint}")


def label(values: dict) -> str:
    """A case's factor values, to name it in messages."""
    return ", ".join(f"{k} = {x}" for k, x in values.items()) or "the base"


def build(resolved: dict, where: str, label: str, *, warmers: bool = True):
    """The bike (on its tires), maneuver and `ride` keywords of a resolved
    case. `warmers=False` checks a warmers start's arguments without
    running the warmers (validation)."""
    from ..vehicle import Bike
    from ..vehicle import maneuvers as mv

    r = resolved
    try:
        bike = Bike.load(r["bike"]["name"])
        if r["bike"]["changes"]:
            bike = bike.override(r["bike"]["changes"])
        if bike.spec.model != "full":
            raise ParameterError(f"bike {bike.name}: a benchmark bike (knife edges, no rider): ride a full bike")
        tires = {}
        for end in ("front", "rear"):
            tire = bike.tires[end] if r["tires"]["names"].get(end) is None else _tire(r["tires"]["names"][end])
            changes = {**r["tires"]["both"], **r["tires"][end]}
            tires[end] = tire.override(changes) if changes else tire
        bike = bike.with_tires(**tires)
        m = dict(r["maneuver"])
        kind = m.pop("kind")
        if kind not in MANEUVERS:
            raise ParameterError(f"maneuver.kind = {kind!r}: one of {', '.join(MANEUVERS)}")
        try:
            maneuver = getattr(mv, kind)(**m)
        except TypeError as e:
            raise ParameterError(f"maneuver {kind}: {e}") from None
    except ParameterError as e:
        raise ParameterError(f"{where}: case {label}: {e}") from None
    return bike, maneuver, build_ride_options(r, where, label, bike if warmers else None)


def build_ride_options(resolved: dict, where: str, label: str, bike=None) -> dict:
    """The `ride` keywords of a resolved case's weather, rider and start;
    with its `bike`, a warmers start's tire temperatures (without, its
    arguments only checked)."""
    from ..units import si
    from ..vehicle.rides import GAIN_UNITS
    from ..warmers import warm

    r = resolved
    try:
        w = r["weather"]
        grip = w["road_grip"]
        if isinstance(grip, bool) or not isinstance(grip, (int, float)) or not 0 < grip <= 2:
            raise ParameterError(f"weather.road_grip = {grip!r}: a factor above 0 and at most 2")
        for key in ("T_air", "T_track"):
            si(w[key], "K", f"weather.{key}", positive=True)
        for key, value in r["rider"].items():
            if key not in GAIN_UNITS:
                raise ParameterError(f"rider.{key}: unknown gain ({', '.join(GAIN_UNITS)})")
            if si(value, GAIN_UNITS[key], f"rider.{key}") < 0:
                raise ParameterError(f"rider.{key} = {value}: must not be negative")
        kwargs = {"t_air": w["T_air"], "t_track": w["T_track"], "road_grip": float(grip), "gains": dict(r["rider"]) or None}
        s = r["start"]
        if s["kind"] == "warmers":
            args = {"temperature": s.get("temperature", "80 degC"), "duration": s.get("duration", "60 min"),
                    "wait": s.get("wait", "0 min")}
            for key, value in args.items():
                si(value, "K" if key == "temperature" else "s", f"start.{key}", positive=key != "wait")
            if bike is not None:
                kwargs["initial_temperature"] = {end: warm(bike.tires[end], **args, t_air=w["T_air"])
                                                 for end in ("front", "rear")}
        elif s["kind"] != "cold":
            raise ParameterError(f"start.kind = {s['kind']!r}: cold or warmers")
    except ParameterError as e:
        raise ParameterError(f"{where}: case {label}: {e}") from None
    return kwargs


def _tire(name: str):
    from ..tire import Tire

    return Tire.load(name)


def _key(resolved: dict, where: str, label: str, memo: dict) -> str:
    """The case's key (module docstring); builds the case, so that a case
    that cannot ride is refused here, before any run. `memo` keeps what
    the study's cases share (most ride one bike on one path), by the part
    of the resolved case that makes it."""
    ride = {k: resolved[k] for k in ("maneuver", "weather", "start", "rider")}
    what = json.dumps([resolved["bike"], resolved["tires"], resolved["maneuver"]], sort_keys=True, default=str)
    if what not in memo:
        bike, maneuver, _ = build(resolved, where, label, warmers=False)
        path = hashlib.sha256(b"".join(a.astype("<f8").tobytes() for a in (maneuver.x, maneuver.y, maneuver.speed)))
        memo[what] = {"bike": bike.raw, "tires": {end: bike.tires[end].raw for end in ("front", "rear")},
                      "path": path.hexdigest()}
    else:  # the weather, start and rider checked as for a case built whole
        build_ride_options(resolved, where, label)
    what = {"build": build_fingerprint(), "version": version(), **memo[what], "ride": ride}
    text = json.dumps(what, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _plain(value, where: str, path: str):
    """A factor value as a study file would give it: a string, number or bool."""
    import numpy as np

    if isinstance(value, (str, bool, int, float)):
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "units") and hasattr(value, "magnitude"):  # a pint quantity
        return f"{value.magnitude!r} {value.units:~}"
    raise ParameterError(f"{where}: key 'factors.{path}': {value!r}: give a number, a string or a quantity")


def _locate(resolved: dict, folder: Path) -> None:
    """Bike, tire and track paths relative to the study file, as `base:` is to its file."""
    def located(name):
        p = Path(name)
        is_path = p.suffix.lower() in (".yaml", ".yml", ".csv") or len(p.parts) > 1
        return str(folder / p) if is_path and not p.is_absolute() else name

    resolved["bike"]["name"] = located(resolved["bike"]["name"])
    for end, name in resolved["tires"]["names"].items():
        if name is not None:
            resolved["tires"]["names"][end] = located(name)
    if "track" in resolved["maneuver"] and isinstance(resolved["maneuver"]["track"], str):
        resolved["maneuver"]["track"] = located(resolved["maneuver"]["track"])


def _merged_base(base, where: str) -> dict:
    if not isinstance(base, dict):
        raise ParameterError(f"{where}: key 'base': a mapping (bike, tires, maneuver, weather, start, rider)")
    unknown = set(base) - set(DEFAULT_BASE)
    if unknown:
        raise ParameterError(f"{where}: key 'base.{sorted(unknown)[0]}': unknown ({', '.join(DEFAULT_BASE)})")
    out = copy.deepcopy(DEFAULT_BASE)
    for key in ("maneuver", "weather", "start", "rider"):
        given = base.get(key, {})
        if not isinstance(given, dict):
            raise ParameterError(f"{where}: key 'base.{key}': a mapping")
        out[key].update(given)
    if out["maneuver"]["kind"] not in MANEUVERS:
        raise ParameterError(f"{where}: key 'base.maneuver.kind': {out['maneuver']['kind']!r}: one of {', '.join(MANEUVERS)}")
    for key, known in (("weather", WEATHER_KEYS), ("start", START_KEYS)):
        bad = set(out[key]) - set(known)
        if bad:
            raise ParameterError(f"{where}: key 'base.{key}.{sorted(bad)[0]}': unknown ({', '.join(known)})")
    bike = base.get("bike", DEFAULT_BASE["bike"])
    if not isinstance(bike, str):
        raise ParameterError(f"{where}: key 'base.bike': a shipped bike's name or a bike YAML path")
    out["bike"] = {"name": bike, "changes": {}}
    tires = base.get("tires", {}) or {}
    if not isinstance(tires, dict) or set(tires) - {"front", "rear", "both"}:
        raise ParameterError(f"{where}: key 'base.tires': a mapping of front, rear or both to dotted tire keys")
    out["tires"] = {end: dict(tires.get(end) or {}) for end in ("front", "rear", "both")}
    out["tires"]["names"] = {"front": None, "rear": None}
    return out


def _check_path(path: str, where: str, key: str) -> None:
    if path in LEAVES:
        return
    if not isinstance(path, str) or not any(path.startswith(root + ".") and len(path) > len(root) + 1 for root in ROOTS):
        raise ParameterError(f"{where}: key '{key}': a factor path is one of {', '.join(LEAVES)}, or starts with one "
                             f"of {', '.join(r + '.' for r in ROOTS)}")
    root, rest = _split(path)
    if root == "weather" and rest not in WEATHER_KEYS:
        raise ParameterError(f"{where}: key '{key}': unknown weather key '{rest}' ({', '.join(WEATHER_KEYS)})")
    if root == "start" and rest not in START_KEYS:
        raise ParameterError(f"{where}: key '{key}': unknown start key '{rest}' ({', '.join(START_KEYS)})")


def _target(path: str) -> str:
    """What a factor path sets, aliases resolved (two paths that set one thing clash)."""
    if path in LEAVES:
        return path
    root, rest = _split(path)
    return f"bike.{BIKE_ALIASES.get(rest, rest)}" if root == "bike" else path


def _split(path: str) -> tuple[str, str]:
    for root in sorted(ROOTS, key=len, reverse=True):
        if path.startswith(root + "."):
            return root, path[len(root) + 1:]
    raise AssertionError(path)


def _apply(resolved: dict, path: str, value) -> None:
    if path == "bike":
        resolved["bike"]["name"] = value
        return
    if path in ("tires.front", "tires.rear"):
        resolved["tires"]["names"][path.split(".")[1]] = value
        return
    root, rest = _split(path)
    if root == "bike":
        resolved["bike"]["changes"][BIKE_ALIASES.get(rest, rest)] = value
    elif root.startswith("tires."):
        resolved["tires"][root.split(".")[1]][rest] = value
    else:
        resolved[root][rest] = value
