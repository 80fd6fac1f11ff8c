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
    design: factorial            # or: {cases: [{maneuver.line: tight}, ...]}

Factor paths start with `bike.` (a key of the bike file), `tires.front.`,
`tires.rear.` or `tires.both.` (a key of the tire file), `maneuver.` (an
argument of the maneuver's function), `weather.` (T_air, T_track,
road_grip), `start.` (kind cold or warmers; temperature, duration, wait) or
`rider.` (a rider gain). Every case is resolved, and its bike, tires and
maneuver built, before any run starts: a bad path or value is a one-line
error naming the study file and the key.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..errors import ParameterError

#: The maneuvers a study may ride, by `kind`.
MANEUVERS = ("slalom", "steady_turn", "straight", "lane_change", "lap")
#: What each root of a factor path changes.
ROOTS = ("bike", "tires.front", "tires.rear", "tires.both", "maneuver", "weather", "start", "rider")
WEATHER_KEYS = ("T_air", "T_track", "road_grip")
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
    from importlib.metadata import version as v

    return v("tirelab")


@dataclass(frozen=True)
class Case:
    """One run of a study: the factor values that make it, the whole
    resolved ride (the base with them applied) and its key, a hash of that
    and the tirelab version."""

    values: dict
    resolved: dict
    key: str = field(init=False)

    def __post_init__(self):
        text = json.dumps({"tirelab": version(), "ride": self.resolved}, sort_keys=True, separators=(",", ":"))
        object.__setattr__(self, "key", hashlib.sha256(text.encode()).hexdigest()[:20])


@dataclass
class Study:
    name: str
    base: dict
    factors: dict[str, list]
    cases: list[Case]
    where: str = "<study>"
    description: str = ""
    #: The study as its file gives it (what the pool's workers rebuild it from).
    raw: dict = field(default_factory=dict)

    @property
    def default_folder(self) -> Path:
        """Where its results go unless told: `NAME-results/` beside its file."""
        where = Path(self.where)
        return (where.parent if where.suffix else Path(".")) / f"{self.name}-results"

    def run(self, folder: str | Path | None = None, *, workers: int | None = None, progress=None):
        """Ride every case not yet stored (`runner.run`); the study's table."""
        from .runner import run

        return run(self, self.default_folder if folder is None else folder, workers=workers, progress=progress)

    @classmethod
    def load(cls, path: str | Path) -> "Study":
        path = Path(path)
        if not path.is_file():
            raise ParameterError(f"{path}: no such study file")
        try:
            raw = yaml.safe_load(path.read_text())
        except yaml.YAMLError as e:
            raise ParameterError(f"{path}: not YAML ({str(e).splitlines()[0]})") from None
        return cls.from_dict(raw, where=str(path))

    @classmethod
    def from_dict(cls, raw, *, where: str = "<study>", validate: bool = True) -> "Study":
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
            if not isinstance(values, list) or not values:
                raise ParameterError(f"{where}: key 'factors.{path}': a non-empty list of values")
        values = _design(raw.get("design", "factorial"), factors, where)
        cases = []
        for v in values:
            resolved = copy.deepcopy(base)
            for path, value in v.items():
                _apply(resolved, path, value)
            cases.append(Case(values=v, resolved=resolved))
        if len({c.key for c in cases}) < len(cases):
            raise ParameterError(f"{where}: key 'design': two cases resolve to the same ride")
        study = cls(name=name, base=base, factors=factors, cases=cases, where=where,
                    description=str(raw.get("description", "")), raw=copy.deepcopy(raw))
        if validate:
            for case in cases:
                study.build(case)  # every case's ride is valid before any starts
        return study

    def build(self, case: Case):
        """The bike (its tires overridden), maneuver and ride keywords of a case."""
        from ..units import si
        from ..vehicle import Bike
        from ..vehicle import maneuvers as mv
        from ..warmers import warm

        r = case.resolved
        label = ", ".join(f"{k} = {v}" for k, v in case.values.items()) or "the base"
        try:
            bike = Bike.load(r["bike"]["name"])
            if r["bike"]["changes"]:
                bike = bike.override(r["bike"]["changes"])
            for end in ("front", "rear"):
                changes = {**r["tires"].get("both", {}), **r["tires"].get(end, {})}
                if changes:
                    bike.tires[end] = bike.tires[end].override(changes)
            m = dict(r["maneuver"])
            kind = m.pop("kind")
            maneuver = getattr(mv, kind)(**m)
            w = r["weather"]
            kwargs = {"t_air": w["T_air"], "t_track": w["T_track"], "road_grip": float(w["road_grip"]),
                      "gains": dict(r["rider"]) or None}
            s = r["start"]
            if s["kind"] == "warmers":
                kwargs["initial_temperature"] = {
                    end: warm(bike.tires[end], temperature=s.get("temperature", "80 degC"),
                              duration=s.get("duration", "60 min"), wait=s.get("wait", "0 min"), t_air=w["T_air"])
                    for end in ("front", "rear")}
            elif s["kind"] != "cold":
                raise ParameterError(f"start.kind = {s['kind']!r}: cold or warmers")
            si(w["T_air"], "K", "weather.T_air", positive=True)
            si(w["T_track"], "K", "weather.T_track", positive=True)
        except ParameterError as e:
            raise ParameterError(f"{self.where}: case {label}: {e}") from None
        except TypeError as e:
            raise ParameterError(f"{self.where}: case {label}: maneuver {kind}: {e}") from None
        return bike, maneuver, kwargs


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
    return out


def _check_path(path: str, where: str, key: str) -> None:
    if not isinstance(path, str) or not any(path.startswith(root + ".") and len(path) > len(root) + 1 for root in ROOTS):
        raise ParameterError(f"{where}: key '{key}': a factor path starts with one of {', '.join(r + '.' for r in ROOTS)}")
    root, rest = _split(path)
    if root == "weather" and rest not in WEATHER_KEYS:
        raise ParameterError(f"{where}: key '{key}': unknown weather key '{rest}' ({', '.join(WEATHER_KEYS)})")
    if root == "start" and rest not in START_KEYS:
        raise ParameterError(f"{where}: key '{key}': unknown start key '{rest}' ({', '.join(START_KEYS)})")


def _split(path: str) -> tuple[str, str]:
    for root in sorted(ROOTS, key=len, reverse=True):
        if path.startswith(root + "."):
            return root, path[len(root) + 1:]
    raise AssertionError(path)


def _apply(resolved: dict, path: str, value) -> None:
    root, rest = _split(path)
    if root == "bike":
        resolved["bike"]["changes"][rest] = value
    elif root.startswith("tires."):
        resolved["tires"][root.split(".")[1]][rest] = value
    else:
        resolved[root][rest] = value


def _design(design, factors: dict, where: str) -> list[dict]:
    """The factor values of every case."""
    if design == "factorial":
        if not factors:
            return [{}]
        names = list(factors)
        return [dict(zip(names, combo)) for combo in itertools.product(*(factors[n] for n in names))]
    if isinstance(design, dict) and set(design) == {"cases"}:
        cases = design["cases"]
        if not isinstance(cases, list) or not cases:
            raise ParameterError(f"{where}: key 'design.cases': a non-empty list of cases (mappings of factor paths)")
        for i, case in enumerate(cases):
            if not isinstance(case, dict):
                raise ParameterError(f"{where}: key 'design.cases[{i}]': a mapping of factor paths to values")
            for path in case:
                _check_path(path, where, f"design.cases[{i}].{path}")
        return [dict(c) for c in cases]
    raise ParameterError(f"{where}: key 'design': 'factorial' or {{cases: [...]}}")
