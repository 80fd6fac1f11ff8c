"""Identification of the layers' properties from the cameras' records:
bounded nonlinear least squares on the logs of the properties, the
covariance and confidence intervals from the Jacobian, an identifiability
report (what this experiment cannot separate, and which change of the
experiment would), and a multi-start option against local minima.

The residuals are (model - measured) / sigma per camera, sigma the camera's
noise (given, or estimated from its records: white, independent noise is
assumed). Each parameter is fitted as z = ln(value / base value),
so its standard deviation in z is its relative one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from ..tire import Tire
from .experiment import COMBINATIONS, PROPERTIES, UNITS, Experiment, Layer, factors_of, scaled
from .measurements import Measurement

#: Relative step of the forward-difference Jacobian (in z): the model is
#: smooth and deterministic (the step sizes do not depend on the
#: parameters), so round-off, about 1e-13 of the rise, is far below it.
JACOBIAN_STEP = 1e-6


@dataclass(frozen=True)
class Parameter:
    material: str
    property: str

    @property
    def name(self) -> str:
        return f"{self.material}.{self.property}"

    @property
    def unit(self) -> str:
        return UNITS[self.property]


def parameters_of(layers: list[Layer], names: list[str] | None, where: str) -> list[Parameter]:
    """The parameters `names` (`material.property`), or both properties of every material of the laminate."""
    materials = list(dict.fromkeys(l.material for l in layers))
    if names is None:
        return [Parameter(m, p) for m in materials for p in PROPERTIES]
    out = []
    for i, name in enumerate(names):
        material, _, prop = name.partition(".")
        if material not in materials or prop not in PROPERTIES:
            raise ParameterError(f"{where}: fit.parameters.{i} '{name}': expected material.property with a material "
                                 f"of the laminate ({', '.join(materials)}) and a property ({', '.join(PROPERTIES)})")
        if Parameter(material, prop) in out:
            raise ParameterError(f"{where}: fit.parameters.{i} '{name}' is listed twice")
        out.append(Parameter(material, prop))
    return out


class Problem:
    """The residuals of an experiment's laminate against its measurements,
    as a function of z (the logs of the parameters over their base values)."""

    def __init__(self, experiment: Experiment, tire: Tire, parameters: list[Parameter],
                 noise: dict[str, float], fixed: dict[Parameter, float] | None = None,
                 cost: list[float] | None = None, weight: float = 1.0):
        self.experiment = experiment
        #: A shared tally of forward runs, each counted as `weight` runs of the experiment's grid.
        self.cost = [0.0] if cost is None else cost
        self.weight = weight
        self.base = experiment.laminate(tire)
        self.parameters = parameters
        self.noise = noise
        #: Held parameters, by their z.
        self.fixed = fixed or {}
        self.measured = {n: m.values for n, m in experiment.measurements.items()}
        #: The last residuals computed, by z and noise: least_squares asks for the Jacobian where it
        #: has just had them, and the forward differences start from them.
        self._last: tuple[bytes, tuple, np.ndarray] | None = None

    def layers(self, z: np.ndarray) -> list[Layer]:
        logs = {(p.material, p.property): float(v) for p, v in zip(self.parameters, z)}
        logs.update({(p.material, p.property): v for p, v in self.fixed.items()})
        return scaled(self.base, factors_of(logs))

    def predict(self, z: np.ndarray) -> dict[str, np.ndarray]:
        self.cost[0] += self.weight
        return self.experiment.run(self.layers(z))

    def residuals(self, z: np.ndarray, predicted: dict[str, np.ndarray] | None = None) -> np.ndarray:
        key = (np.asarray(z, float).tobytes(), tuple(self.noise[n] for n in self.measured))
        if predicted is None and self._last is not None and self._last[:2] == key:
            return self._last[2].copy()
        p = self.predict(z) if predicted is None else predicted
        r = np.concatenate([((p[n] - self.measured[n]) / self.noise[n]).ravel() for n in self.measured])
        self._last = (*key, r)
        return r.copy()

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        r0 = self.residuals(z)
        cols = []
        for i in range(len(z)):
            dz = np.array(z, float)
            dz[i] += JACOBIAN_STEP
            cols.append((self.residuals(dz) - r0) / JACOBIAN_STEP)
        return np.column_stack(cols) if cols else np.zeros((r0.size, 0))


@dataclass
class Fit:
    """A fit's result. `values` in SI by parameter name; `covariance` of the
    z (natural logs) of the identified parameters; `held` the parameters the
    experiment did not identify, kept at their base values."""

    experiment: Experiment
    tire: Tire
    parameters: list[Parameter]
    base: dict[str, float]
    values: dict[str, float]
    covariance: np.ndarray
    noise: dict[str, float]
    level: float
    held: list[Parameter]
    #: Of the first fit of every listed parameter: its covariance (z) and parameters, for the combinations.
    full_parameters: list[Parameter]
    full_covariance: np.ndarray
    fitted: dict[str, np.ndarray]
    rms: dict[str, float]
    runs: int
    starts: list[dict] = field(default_factory=list)
    suggestions: list[dict] = field(default_factory=list)
    max_relative_uncertainty: float = 0.1
    #: Per identified parameter: the shift (in its log) the grid's
    #: discretization error gives the fit, estimated from a grid twice as fine.
    grid_bias: dict[str, float] = field(default_factory=dict)
    #: The weak directions checked on the refined grid, and their sensitivity's relative change there.
    grid_checks: dict[str, float] = field(default_factory=dict)
    #: Identified parameters that ended on a bound (their interval then means little).
    at_bound: list[str] = field(default_factory=list)
    #: Whether the last local fit met its tolerances (not its evaluation limit).
    converged: bool = True
    #: The fitted model's largest face temperature rise, K: the properties are taken as constant over it.
    peak_rise: float = 0.0

    @property
    def z_quantile(self) -> float:
        from scipy.stats import norm

        return float(norm.ppf(0.5 + 0.5 * self.level))

    def std(self) -> dict[str, float]:
        """Standard deviation of each identified parameter's log (its relative uncertainty)."""
        return {p.name: float(math.sqrt(self.covariance[i, i])) for i, p in enumerate(self.parameters)}

    def interval(self, name: str) -> tuple[float, float]:
        """The confidence interval of a parameter at `level`, symmetric in
        the log, widened by the grid's bias estimate (`grid_bias`)."""
        s = self.std()[name] * self.z_quantile + abs(self.grid_bias.get(name, 0.0))
        return self.values[name] * math.exp(-s), self.values[name] * math.exp(s)

    def correlation(self) -> np.ndarray:
        d = np.sqrt(np.diag(self.covariance))
        return self.covariance / np.outer(d, d)

    def combinations(self) -> list[dict]:
        """Per material with both properties listed: the relative
        uncertainty of its conductivity and heat capacity and of the
        combinations the data may determine instead, diffusivity k/(rho c)
        and effusivity sqrt(k rho c) (all parameters free, at the fit)."""
        idx = {p: i for i, p in enumerate(self.full_parameters)}
        out = []
        for m in dict.fromkeys(p.material for p in self.full_parameters):
            k, c = Parameter(m, "conductivity"), Parameter(m, "heat_capacity")
            if k not in idx or c not in idx:
                continue

            def std(wk: float, wc: float) -> float:
                a = np.zeros(len(idx))
                a[idx[k]], a[idx[c]] = wk, wc
                return math.sqrt(float(a @ self.full_covariance @ a))

            sk, sc = std(1.0, 0.0), std(0.0, 1.0)
            cov = self.full_covariance[idx[k], idx[c]]
            out.append({"material": m, "conductivity": sk, "heat_capacity": sc,
                        "diffusivity": std(1.0, -1.0), "effusivity": std(0.5, 0.5),
                        "correlation": float(cov / (sk * sc)) if math.isfinite(sk * sc) and sk * sc > 0 else math.nan})
        return out

    def report(self) -> str:
        """The fit, its intervals, correlations and identifiability, as text."""
        pct = round(100 * self.level)
        lines = [f"{self.experiment.spec.name}: {sum(m.values.size for m in self.experiment.measurements.values())} "
                 f"readings of {len(self.experiment.measurements)} camera(s), {self.runs} forward runs"]
        for n, s in self.noise.items():
            lines.append(f"  camera {n}: noise {s:.3g} K, fit rms {self.rms[n]:.3g} K")
        lines.append(f"identified ({pct} % intervals; at {self.experiment.spec.temperature - 273.15:g} degC):")
        for p in self.parameters:
            lo, hi = self.interval(p.name)
            lines.append(f"  {p.name:<28} {self.values[p.name]:.4g} {p.unit}  [{lo:.4g}, {hi:.4g}]  "
                         f"(+-{100 * self.std()[p.name]:.2g} %, grid {100 * self.grid_bias.get(p.name, 0.0):+.2g} %; "
                         f"base {self.base[p.name]:.4g})")
        if len(self.parameters) > 1:
            c = self.correlation()
            lines.append("correlation:")
            for i, p in enumerate(self.parameters):
                lines.append(f"  {p.name:<28} " + " ".join(f"{c[i, j]:+.2f}" for j in range(len(self.parameters))))
        combined = {p.material: p.property for p in self.parameters if p.property in COMBINATIONS}
        for p in self.held:
            if p.material in combined:
                kept = "diffusivity" if combined[p.material] == "effusivity" else "effusivity"
                lines.append(f"not separated: {p.name}, fitted through {p.material}.{combined[p.material]} "
                             f"(its {kept} the base tire's)")
            else:
                lines.append(f"not identified, held at the base tire's value: {p.name} ({self.base[p.name]:.4g} {p.unit})")
        limit = self.max_relative_uncertainty
        for c in self.combinations():
            k_ok, c_ok = c["conductivity"] <= limit, c["heat_capacity"] <= limit
            if k_ok and c_ok:
                continue
            got = [n for n in ("diffusivity", "effusivity") if c[n] <= limit]
            which = f"it determines their {' and '.join(got)} (+-{', +-'.join(f'{100 * c[n]:.2g} %' for n in got)})" \
                if got else (f"nor their diffusivity (+-{100 * c['diffusivity']:.2g} %) or effusivity "
                             f"(+-{100 * c['effusivity']:.2g} %)")
            lines.append(f"cannot separate {c['material']}'s conductivity and heat capacity (+-{100 * c['conductivity']:.2g} "
                         f"and +-{100 * c['heat_capacity']:.2g} %, correlation {c['correlation']:+.2f}): {which}")
        if self.suggestions:
            lines.append("changes of the test, and what they would identify of what it did not "
                         "(from their Jacobians at the base tire, the same cameras and noise; before the grid's check):")
        for s in self.suggestions:
            if s["identified"]:
                lines.append(f"  {s['change']}: would identify {', '.join(s['identified'])}")
            else:
                lines.append(f"  {s['change']}: would identify none of them")
        if self.held and self.parameters:
            lines.append("the intervals take the held values as exact: an error in them moves the identified ones "
                         "through their correlation")
        for name in self.at_bound:
            lines.append(f"warning: {name} ended on its bound (fit.bounds): its interval means little")
        if not self.converged:
            lines.append("warning: the last fit stopped at its evaluation limit, not at its tolerances")
        if self.peak_rise > 50.0:
            lines.append(f"warning: the faces rise by up to {self.peak_rise:.0f} K: the properties are identified as "
                         "constants over it, at the sample's temperature; a weaker laser keeps that true")
        for s in self.starts[1:]:
            if s["distinct"]:
                lines.append(f"start {s['start']}: another minimum, cost {s['cost']:.6g} against {self.starts[0]['cost']:.6g}")
        return "\n".join(lines)


def _fit_local(problem: Problem, z0: np.ndarray, bound: float):
    from scipy.optimize import least_squares

    return least_squares(problem.residuals, z0, jac=lambda z: problem.jacobian(z), bounds=(-bound, bound),
                         method="trf", x_scale=1.0, xtol=1e-7, ftol=1e-9, gtol=1e-10, max_nfev=40)


def _covariance(jac: np.ndarray, spread: float) -> np.ndarray:
    """(J^T J)^-1 by the SVD, a direction the data do not see given the variance `spread`^2 (`_split`)."""
    if jac.shape[1] == 0:
        return np.zeros((0, 0))
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    return _split(s, vt, spread)


def _split(s: np.ndarray, vt: np.ndarray, spread: float) -> np.ndarray:
    """The covariance of z from the singular values and vectors of J: the
    inverse over the directions seen, and along each direction not seen (a
    zero singular value) the variance `spread`^2 of the bounds (the data say
    nothing there: anything within them is as likely)."""
    seen = s > (s.max() if s.size else 0.0) * 1e-12
    inv = np.where(seen, 1.0 / np.where(seen, s, 1.0) ** 2, spread**2)
    return (vt.T * inv) @ vt


#: A direction of the parameters whose sensitivity changes by more than
#: this share when the grid is refined is seen through the discretization,
#: not the physics (a second-order error falls 4 times by refining twice).
GRID_DEPENDENCE = 0.25


def _grid_checked(jac: np.ndarray, fine: Problem, z: np.ndarray, limit: float, spread: float,
                  r0: np.ndarray | None = None, among: np.ndarray | None = None):
    """The covariance of z (`_split`), with every weak direction (standard
    deviation over a tenth of `limit`) checked on the refined grid of
    `fine`: a direction whose sensitivity there differs by more than
    GRID_DEPENDENCE is one the data do not determine (only directions with
    a part over 0.3 in the parameters `among`, a mask, when given). Returns
    the covariance and, per checked direction, its sensitivity's change."""
    if jac.shape[1] == 0:
        return np.zeros((0, 0)), {}
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    weak = [k for k in range(len(s)) if s[k] > 0 and not s[k] * limit / 10 >= 1.0
            and (among is None or np.linalg.norm(vt[k][among]) > 0.3)]
    checks = {}
    if weak:
        r0 = fine.residuals(z) if r0 is None else r0
        for k in weak:
            g = jac @ vt[k]
            g_fine = (fine.residuals(z + JACOBIAN_STEP * vt[k]) - r0) / JACOBIAN_STEP
            change = float(np.linalg.norm(g_fine - g) / max(float(np.linalg.norm(g)), 1e-300))
            checks[" ".join(f"{v:+.2f}" for v in vt[k])] = change
            if not change <= GRID_DEPENDENCE:
                s[k] = 0.0
    return _split(s, vt, spread), checks


def fit(experiment: Experiment, tire: Tire, *, starts: int | None = None, seed: int = 0,
        suggest: bool = True) -> Fit:
    """Fits the experiment's parameters to its measurements, starting from
    the tire's properties at the sample's temperature.

    1. Each camera's noise: given, or estimated from its records alone
       (`record_noise`).
    2. Screening: the Jacobian at the base tire; a parameter whose standard
       deviation there is over 3 times `max_relative_uncertainty` is held
       at its base value (the linearisation's margin), the rest fitted.
    3. The fit (from the base, and from `starts - 1` Latin-hypercube
       points); then any fitted parameter whose standard deviation at the
       solution is over the limit is held too and the rest refitted.
    4. The covariance of the identified parameters, (J^T J)^-1 times the
       reduced chi-square where that exceeds 1 (a misfit widens the
       intervals, never narrows them); and, for the report, that of every
       listed parameter at the solution.
    """
    spec = experiment.spec.fit
    base = experiment.laminate(tire)
    params = parameters_of(base, spec.parameters, experiment.where)
    bound = math.log(spec.bounds)
    limit = spec.max_relative_uncertainty
    measured = experiment.measurements
    noise = {}
    for n, m in measured.items():
        try:
            noise[n] = experiment.spec.cameras[n].noise or record_noise(m.values)
        except ValueError as e:
            raise ParameterError(f"{experiment.where}: cameras.{n}.noise: {m.file} has {e}: give the camera's "
                                 "noise") from None
    cost = [0.0]
    listed = list(params)

    def problem_of(free: list[Parameter], z: dict[Parameter, float], grid: Experiment = experiment,
                   weight: float = 1.0) -> Problem:
        return Problem(grid, tire, free, noise, fixed={q: z.get(q, 0.0) for q in listed if q not in free}, cost=cost,
                       weight=weight)

    z: dict[Parameter, float] = {}
    screen = problem_of(params, z)
    std0 = np.sqrt(np.diag(_covariance(screen.jacobian(np.zeros(len(params))), bound)))
    free = [p for p, s in zip(params, std0) if s <= 3 * limit]
    refined, coarse = experiment.refined(), experiment.refined(0.5)
    sols: list = []
    estimated = False
    checks: dict[str, float] = {}
    cov, chi2, jac, bias = np.zeros((0, 0)), 1.0, np.zeros((0, 0)), np.zeros(0)
    for attempt in range(2):
        while free:
            problem = problem_of(free, z)
            z0s = [np.array([z.get(p, 0.0) for p in free])]
            n_starts = spec.starts if starts is None else starts
            if n_starts > 1 and not sols:
                from scipy.stats import qmc

                z0s += list(qmc.scale(qmc.LatinHypercube(d=len(free), seed=seed).random(n_starts - 1),
                                      [-0.8 * bound] * len(free), [0.8 * bound] * len(free)))
            if not sols:
                # the first fit, and the other starts, on a grid twice as coarse (a sixteenth of the
                # cost): the fit on the grid then starts from their best
                rough = problem_of(free, z, coarse, 1 / 16)
                sols = [_fit_local(rough, z0, bound) for z0 in z0s]
                z0s = [min(sols, key=lambda r: r.cost).x]
            tried = [_fit_local(problem, z0, bound) for z0 in z0s]
            best = min(tried, key=lambda r: r.cost)
            if not estimated:
                # the noise of each camera not given: from the fit's residuals (the record's own
                # estimate takes the signal's curvature for noise where frames are sparse)
                estimated = True
                fresh = _noise(problem, best.x, {n: experiment.spec.cameras[n].noise for n in measured})
                if any(abs(fresh[n] / noise[n] - 1) > 0.05 for n in measured):
                    noise.update(fresh)
                    problem = problem_of(free, z)
                    best = _fit_local(problem, best.x, bound)
            z.update(zip(free, best.x))
            jac = problem.jacobian(best.x)
            chi2 = 2.0 * best.cost / max(jac.shape[0] - len(free), 1)
            # the grid's error, estimated from a grid twice as fine (second order: 4/3 of the
            # difference), and the shift it gives the fit: the model error the intervals add
            fine = problem_of(free, z, refined, 16)  # a refined run costs about 16 of the grid's
            r_fine = fine.residuals(best.x)
            bias = np.linalg.lstsq(jac, 4.0 / 3.0 * (r_fine - best.fun), rcond=None)[0]
            cov = _covariance(jac, bound) * max(1.0, chi2)
            out = [p for p, u in zip(free, np.sqrt(np.diag(cov) + bias**2)) if not u <= limit]
            if not out:
                # what is left, with its weak directions checked on the refined grid
                cov, checks = _grid_checked(jac, fine, best.x, limit, bound, r_fine)
                cov *= max(1.0, chi2)
                out = [p for p, u in zip(free, np.sqrt(np.diag(cov) + bias**2)) if not u <= limit]
            if not out:
                break
            free = [p for p in free if p not in out]
            for p in out:  # held at the base tire's value
                z.pop(p, None)
        # every listed parameter at the solution, for the report's combinations
        if free == params:
            full_cov, full_checks = cov, checks
            break
        whole = problem_of(params, z)
        zw = np.array([z.get(p, 0.0) for p in params])
        jac_all = whole.jacobian(zw)
        full_cov, full_checks = _covariance(jac_all, bound) * max(1.0, chi2), {}
        claimed = {m for m, _ in _determined_combinations(params, free, full_cov, limit)}
        if claimed:
            # a combination the report would claim: its directions checked on the refined grid first
            among = np.array([p.material in claimed for p in params])
            full_cov, full_checks = _grid_checked(jac_all, problem_of(params, z, refined, 16), zw, limit, bound,
                                                  among=among)
            full_cov *= max(1.0, chi2)
        # a material whose conductivity and heat capacity are both held: the
        # combination the test determines, fitted as one parameter
        combos = [Parameter(m, c) for m, c in _determined_combinations(params, free, full_cov, limit)]
        if attempt or not combos:
            break
        listed += combos
        free += combos
    if not free:
        cov, chi2, jac, bias = np.zeros((0, 0)), 1.0, np.zeros((0, 0)), np.zeros(0)
    held = [p for p in params if p not in free]
    final = problem_of(free, z)
    zf = np.array([z[p] for p in free])
    fitted = final.predict(zf)
    rms = {n: float(np.sqrt(np.mean((fitted[n] - m.values) ** 2))) for n, m in measured.items()}
    base_values = {p.name: _base_value(base, p) for p in listed}
    result = Fit(experiment=experiment, tire=tire, parameters=free, base=base_values,
                 values={p.name: base_values[p.name] * math.exp(z[p]) for p in free},
                 covariance=cov, noise=noise, level=spec.level, held=held,
                 full_parameters=params, full_covariance=full_cov, fitted=fitted, rms=rms, runs=round(cost[0]),
                 max_relative_uncertainty=limit, grid_bias={p.name: float(b) for p, b in zip(free, bias)},
                 grid_checks=full_checks, at_bound=[p.name for p in free if abs(z[p]) > 0.999 * bound],
                 converged=bool(best.status > 0) if free else True,
                 peak_rise=max(float(np.max(v)) for v in fitted.values()) - experiment.spec.temperature)
    ranked = sorted(sols, key=lambda r: r.cost)
    result.starts = [{"start": i, "cost": float(r.cost),
                      "distinct": bool(np.max(np.abs(r.x - ranked[0].x)) > 0.01 and r.cost > ranked[0].cost * (1 + 1e-6))}
                     for i, r in enumerate(ranked)]
    if held and suggest:
        result.suggestions = suggestions(experiment, tire, params, noise, limit, held)
        result.runs += sum(len(params) + 1 for _ in result.suggestions)
    return result


def _determined_combinations(params: list[Parameter], free: list[Parameter], cov: np.ndarray,
                             limit: float) -> list[tuple[str, str]]:
    """(material, combination) for each material with both properties listed
    and held whose effusivity or diffusivity `cov` (of `params`) determines
    within `limit` (the better determined of the two)."""
    idx = {p: i for i, p in enumerate(params)}
    out = []
    for m in dict.fromkeys(p.material for p in params):
        k, c = Parameter(m, "conductivity"), Parameter(m, "heat_capacity")
        if k not in idx or c not in idx or k in free or c in free:
            continue
        stds = {}
        for name in COMBINATIONS:
            # the log of the combination: wk z_k + wc z_c over the norm the exponents give it
            # ln e = (z_k + z_c) / 2, ln a = z_k - z_c
            a = np.zeros(len(params))
            a[idx[k]], a[idx[c]] = (0.5, 0.5) if name == "effusivity" else (1.0, -1.0)
            stds[name] = math.sqrt(float(a @ cov @ a))
        best = min(stds, key=stds.get)
        if stds[best] <= limit:
            out.append((m, best))
    return out


def _noise(problem: Problem, z: np.ndarray, given: dict) -> dict[str, float]:
    """Each camera's noise: given, or the rms of its residuals, with the
    degrees of freedom the fit used shared by readings."""
    pred = problem.predict(z)
    total = sum(v.size for v in problem.measured.values())
    out = {}
    for n, meas in problem.measured.items():
        if given[n] is not None:
            out[n] = given[n]
            continue
        dof = meas.size * (1.0 - len(z) / total)
        out[n] = max(float(math.sqrt(np.sum((pred[n] - meas) ** 2) / dof)), 1e-6)
    return out


def record_noise(values: np.ndarray) -> float:
    """A camera's noise from its records alone: the robust spread of the
    second differences in time of each pixel's history (for white noise
    sigma, x[i+1] - 2 x[i] + x[i-1] has the deviation sqrt(6) sigma; the
    smooth signal adds little, and the median ignores the frames at the
    laser's switching)."""
    d2 = np.diff(values, n=2, axis=0).ravel()
    if d2.size == 0:
        raise ValueError("fewer than 3 frames")
    return max(float(np.median(np.abs(d2)) / 0.674489750196 / math.sqrt(6.0)), 1e-6)


def _base_value(layers: list[Layer], p: Parameter) -> float:
    layer = next(l for l in layers if l.material == p.material)
    k, c = layer.conductivity, layer.heat_capacity
    return {"conductivity": k, "heat_capacity": c, "effusivity": math.sqrt(k * c), "diffusivity": k / c}[p.property]


#: The changes of the experiment the identifiability report tries: (what, the change).
VARIANTS = (
    ("a spot half as wide", {"radius": 0.5}),
    ("a spot twice as wide", {"radius": 2.0}),
    ("heating and recording three times as long", {"duration": 3.0}),
    ("twice the laser power", {"power": 2.0}),
)


def suggestions(experiment: Experiment, tire: Tire, params: list[Parameter], noise: dict[str, float],
                limit: float, held: list[Parameter]) -> list[dict]:
    """For each variant of the experiment (same cameras, pixels, frame rate
    and noise), which of the `held` parameters its Jacobian at the base
    tire would determine within `limit` (all of `params` free)."""
    spec = experiment.spec
    out = []
    for what, change in VARIANTS:
        laser = spec.laser
        duration = spec.duration
        if "radius" in change:
            radius = laser.radius * change["radius"]
            if radius >= spec.grid.half_width:
                continue
            laser = laser.model_copy(update={"radius": radius})
        if "power" in change:
            laser = laser.model_copy(update={"power": laser.power * change["power"]})
        # the same cameras (records of zeros: a Jacobian does not see them)
        cams = {}
        for n, m in experiment.measurements.items():
            times = m.times
            if "duration" in change:
                rate = (len(times) - 1) / (times[-1] - times[0])
                times = times[0] + np.arange(round((times[-1] - times[0]) * change["duration"] * rate) + 1) / rate
                times = times[times <= spec.duration * change["duration"]]
            cams[n] = Measurement(m.file, times, m.pixels, np.zeros((len(times), len(m.pixels))))
        if "duration" in change:
            duration = spec.duration * change["duration"]
            laser = laser.model_copy(update={"start": laser.start * change["duration"],
                                             "stop": laser.stop * change["duration"]})
        variant = Experiment(spec.model_copy(update={"laser": laser, "duration": duration}), experiment.where,
                             experiment.folder, cams)
        jac = Problem(variant, tire, params, noise).jacobian(np.zeros(len(params)))
        std = np.sqrt(np.diag(_covariance(jac, math.log(spec.fit.bounds))))
        out.append({"change": what,
                    "identified": [p.name for p, s in zip(params, std) if p in held and s <= limit],
                    "std": {p.name: float(s) for p, s in zip(params, std)}})
    return out
