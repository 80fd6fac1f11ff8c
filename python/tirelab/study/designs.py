"""Designs: how a study's factors become cases.

    design: factorial                                   # every combination of the factors' lists
    design: {cases: [{maneuver.line: tight}, ...]}      # the cases listed (no `factors:`)
    design: {latin_hypercube: {samples: 20, seed: 1}}   # factors as ranges [low, high]
    design: {sobol: {samples: 64, seed: 1, second_order: false}}   # ranges; Sobol indices after
    design: {optimize: {trials: 40, seed: 1, batch: 4,
                        objectives: {rear.window.time_in[s]: maximize,
                                     rear.T_tread_core.peak[degC]: minimize},
                        constraints: ["rear.pressure_gain[bar] <= 0.2"]}}

A range is two quantities in one unit (or two numbers; two whole numbers,
a count such as cones or laps, give whole numbers). An optimization
takes a factor of two quantities (or numbers) as a range and any other list
as its choices. Its cases are not known before it runs: each batch of trials
is asked of the sampler once the previous batch is told (Optuna's ask and
tell), so the trials depend on the seed and the batch, never on how many
processes ride them; a rerun asks the same trials and finds them stored.
Its sampler: `auto` (TPE, one objective or several), `tpe`, `nsga2`
(population: the batch, at least 4) or `random`.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field

from ..errors import ParameterError

KINDS = ("factorial", "cases", "latin_hypercube", "sobol", "optimize")
DIRECTIONS = ("maximize", "minimize")
#: Metrics that are not numbers (an optimization cannot aim at them).
NOT_NUMBERS = ("crashed", "crash")
#: A constraint: a metric, <= or >=, a number in the metric's unit.
_CONSTRAINT = re.compile(r"^\s*(\S+)\s*(<=|>=)\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$")


@dataclass(frozen=True)
class Range:
    """A factor over [low, high], in `unit` (pint's short form; '' for a
    number)."""

    path: str
    low: float
    high: float
    unit: str
    #: Both ends whole numbers without a unit (a count: cones, laps): values rounded to whole numbers.
    integer: bool = False

    def value(self, x: float):
        """The factor value at `x` (in the range's unit), as a study file would give it."""
        if self.integer:
            return int(round(x))
        return x if not self.unit else f"{x!r} {self.unit}"


@dataclass(frozen=True)
class Design:
    """The design of a study: its kind, the factor values of its cases
    (none yet for an optimization) and what the analysis needs (the Sobol
    problem, the optimization's space, objectives and constraints)."""

    kind: str
    values: list[dict]
    options: dict = field(default_factory=dict)
    ranges: tuple[Range, ...] = ()
    choices: dict = field(default_factory=dict)
    objectives: dict = field(default_factory=dict)
    constraints: tuple[tuple[str, str, float], ...] = ()

    def sobol_problem(self) -> dict:
        """SALib's description of the factors of a Sobol design."""
        return {"num_vars": len(self.ranges), "names": [r.path for r in self.ranges],
                "bounds": [[r.low, r.high] for r in self.ranges]}

    @classmethod
    def from_description(cls, d: dict, cases: int) -> "Design":
        """The design a study's folder recorded (`describe`), for its
        analysis: its values are not kept, only how many cases it had."""
        return cls(d["kind"], [{}] * cases, d.get("options", {}), tuple(Range(*x) for x in d.get("ranges", [])),
                   d.get("choices", {}), d.get("objectives", {}), tuple(tuple(c) for c in d.get("constraints", [])))

    def describe(self) -> dict:
        """The design as plain data (what a study's folder records of it)."""
        return {"kind": self.kind, "options": self.options,
                "ranges": [[r.path, r.low, r.high, r.unit, r.integer] for r in self.ranges],
                "choices": self.choices, "objectives": self.objectives,
                "constraints": [list(c) for c in self.constraints]}


def design(raw, factors: dict, where: str, check_path, check_metric) -> Design:
    """The design `raw` of a study file over `factors`. `check_path(path,
    key)` refuses a bad factor path, `check_metric(name, key)` a name that
    is no metric."""
    if raw == "factorial":
        if not factors:
            return Design("factorial", [{}])
        names = list(factors)
        return Design("factorial", [dict(zip(names, combo)) for combo in itertools.product(*(factors[n] for n in names))])
    if not isinstance(raw, dict) or len(raw) != 1 or next(iter(raw)) not in KINDS[1:]:
        raise ParameterError(f"{where}: key 'design': 'factorial', {{cases: [...]}}, {{latin_hypercube: ...}}, "
                             f"{{sobol: ...}} or {{optimize: ...}}")
    kind, options = next(iter(raw.items()))
    if kind == "cases":
        return Design("cases", _cases(options, factors, where, check_path))
    if kind == "latin_hypercube":
        return _latin_hypercube(options, factors, where)
    if kind == "sobol":
        return _sobol(options, factors, where)
    return _optimize(options, factors, where, check_metric)


def _cases(cases, factors: dict, where: str, check_path) -> list[dict]:
    if factors:
        raise ParameterError(f"{where}: key 'factors': a design of listed cases takes its factor values from "
                             f"the cases; leave 'factors' out")
    if not isinstance(cases, list) or not cases:
        raise ParameterError(f"{where}: key 'design.cases': a non-empty list of cases (mappings of factor paths)")
    for i, case in enumerate(cases):
        if not isinstance(case, dict):
            raise ParameterError(f"{where}: key 'design.cases[{i}]': a mapping of factor paths to values")
        for path in case:
            check_path(path, f"design.cases[{i}].{path}")
    return [dict(c) for c in cases]


def _options(options, kind: str, allowed: dict, where: str) -> dict:
    """A design's options: only the `allowed` keys (name: default, or ...
    when required)."""
    if not isinstance(options, dict):
        raise ParameterError(f"{where}: key 'design.{kind}': a mapping ({', '.join(allowed)})")
    unknown = set(options) - set(allowed)
    if unknown:
        raise ParameterError(f"{where}: key 'design.{kind}.{sorted(unknown)[0]}': unknown ({', '.join(allowed)})")
    out = {}
    for key, default in allowed.items():
        if key not in options and default is ...:
            raise ParameterError(f"{where}: key 'design.{kind}.{key}': required")
        out[key] = options.get(key, default)
    return out


def _count(value, key: str, where: str, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise ParameterError(f"{where}: key '{key}': {value!r}: a whole number, {least} or more")
    return value


def _range(path: str, values, where: str, kind: str) -> Range:
    from ..units import ureg

    if not isinstance(values, list) or len(values) != 2:
        raise ParameterError(f"{where}: key 'factors.{path}': a {kind} takes a range [low, high]")
    try:
        low, high = (ureg.Quantity(v) if isinstance(v, str) else ureg.Quantity(float(v)) for v in values)
        unit = low.units
        lo, hi = float(low.magnitude), float(high.to(unit).magnitude)
    except Exception as e:
        raise ParameterError(f"{where}: key 'factors.{path}': {values}: not a range of quantities in one "
                             f"unit ({str(e).splitlines()[0]})") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        raise ParameterError(f"{where}: key 'factors.{path}': {values}: the high end must be above the low")
    integer = all(isinstance(v, int) and not isinstance(v, bool) for v in values)
    return Range(path, lo, hi, "" if unit == ureg.dimensionless else f"{unit:~}", integer)


def _ranges(factors: dict, where: str, kind: str) -> tuple[Range, ...]:
    if not factors:
        raise ParameterError(f"{where}: key 'factors': a {kind} needs factors with their ranges")
    return tuple(_range(path, values, where, kind) for path, values in factors.items())


def _latin_hypercube(options, factors: dict, where: str) -> Design:
    """`samples` cases, each factor's range cut into as many equal strata
    with one sample in each (McKay, Beckman and Conover 1979; scipy's
    `qmc.LatinHypercube`, seeded: the same seed, the same cases)."""
    from scipy.stats import qmc

    o = _options(options, "latin_hypercube", {"samples": ..., "seed": 0}, where)
    n = _count(o["samples"], "design.latin_hypercube.samples", where, 2)
    _count(o["seed"], "design.latin_hypercube.seed", where, 0)
    ranges = _ranges(factors, where, "Latin hypercube")
    sample = qmc.LatinHypercube(d=len(ranges), seed=o["seed"]).random(n)
    values = [{r.path: r.value(float(r.low + u * (r.high - r.low))) for r, u in zip(ranges, row)} for row in sample]
    return Design("latin_hypercube", values, o, ranges)


def _sobol(options, factors: dict, where: str) -> Design:
    """Saltelli's sampling for Sobol indices (SALib's `sobol.sample`,
    scrambled Sobol sequence, seeded): `samples` (N, a power of 2) base
    points give N (d + 2) cases for d factors, N (2 d + 2) with second-order
    indices."""
    from SALib.sample import sobol as saltelli

    o = _options(options, "sobol", {"samples": ..., "seed": 0, "second_order": False}, where)
    n = _count(o["samples"], "design.sobol.samples", where, 2)
    _count(o["seed"], "design.sobol.seed", where, 0)
    if n & (n - 1):
        raise ParameterError(f"{where}: key 'design.sobol.samples': {n}: a power of 2 (Sobol sequences are "
                             f"balanced only there)")
    if not isinstance(o["second_order"], bool):
        raise ParameterError(f"{where}: key 'design.sobol.second_order': true or false")
    ranges = _ranges(factors, where, "Sobol design")
    d = Design("sobol", [], o, ranges)
    x = saltelli.sample(d.sobol_problem(), n, calc_second_order=o["second_order"], scramble=True, seed=o["seed"])
    return Design("sobol", [{r.path: r.value(float(u)) for r, u in zip(ranges, row)} for row in x], o, ranges)


def _optimize(options, factors: dict, where: str, check_metric) -> Design:
    o = _options(options, "optimize", {"trials": ..., "objectives": ..., "seed": 0, "batch": 4,
                                       "constraints": [], "sampler": "auto"}, where)
    _count(o["trials"], "design.optimize.trials", where, 1)
    _count(o["seed"], "design.optimize.seed", where, 0)
    _count(o["batch"], "design.optimize.batch", where, 1)
    if o["sampler"] not in ("auto", "tpe", "nsga2", "random"):
        raise ParameterError(f"{where}: key 'design.optimize.sampler': {o['sampler']!r}: auto, tpe, nsga2 or random")
    objectives = o["objectives"]
    if not isinstance(objectives, dict) or not objectives:
        raise ParameterError(f"{where}: key 'design.optimize.objectives': a mapping of metrics to maximize or minimize")
    for name, direction in objectives.items():
        check_metric(name, f"design.optimize.objectives.{name}")
        if name in NOT_NUMBERS:
            raise ParameterError(f"{where}: key 'design.optimize.objectives.{name}': not a number to optimize")
        if direction not in DIRECTIONS:
            raise ParameterError(f"{where}: key 'design.optimize.objectives.{name}': {direction!r}: maximize or minimize")
    if not isinstance(o["constraints"], list):
        raise ParameterError(f"{where}: key 'design.optimize.constraints': a list like ['METRIC <= VALUE']")
    constraints = []
    for i, text in enumerate(o["constraints"]):
        m = _CONSTRAINT.match(text) if isinstance(text, str) else None
        if m is None:
            raise ParameterError(f"{where}: key 'design.optimize.constraints[{i}]': {text!r}: 'METRIC <= VALUE' "
                                 f"or 'METRIC >= VALUE' (VALUE a number in the metric's unit)")
        check_metric(m[1], f"design.optimize.constraints[{i}]")
        if m[1] in NOT_NUMBERS:
            raise ParameterError(f"{where}: key 'design.optimize.constraints[{i}]': {m[1]!r} is not a number")
        constraints.append((m[1], m[2], float(m[3])))
    if not factors:
        raise ParameterError(f"{where}: key 'factors': an optimization needs factors (ranges or choices)")
    ranges, choices = [], {}
    for path, values in factors.items():
        if len(values) == 2 and all(_numeric(v) for v in values):
            ranges.append(_range(path, values, where, "optimization"))
        else:
            choices[path] = list(values)
    return Design("optimize", [], o, tuple(ranges), choices, dict(objectives), tuple(constraints))


def _numeric(value) -> bool:
    """A number, or a string that starts with one (a quantity)."""
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    return isinstance(value, str) and re.match(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?(\s|$)", value) is not None
