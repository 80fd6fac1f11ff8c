"""A fit's products: the fitted tire (a YAML over the base tire that
overrides the identified properties and carries the fit's covariance), the
figure of measured against fitted curves, and the fit's uncertainty carried
forward to a thermal run."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import yaml

from .. import __version__
from ..files import written_whole
from ..tire import Tire
from .experiment import COMBINATIONS, factors_of
from .fit import Fit

#: The tables a property scales: heat capacity rho c through the specific heat (the density is kept).
_TABLE = {"conductivity": "conductivity", "heat_capacity": "specific_heat"}


def _base_reference(tire: Tire, out: Path) -> str:
    """How the fitted YAML names its base: a shipped tire by name, a file by its path from the YAML's folder."""
    where = Path(tire.where)
    if where.parent.resolve() == Tire.shipped().resolve():
        return where.stem
    return os.path.relpath(where.resolve(), out.parent.resolve())


def scaled_tables(tire: Tire, factors: dict[tuple[str, str], float]) -> dict:
    """The `materials` overrides of `tire` with each (material, property)'s
    table multiplied by its factor (its temperature dependence kept)."""
    out: dict = {}
    for (material, prop), f in factors.items():
        table = getattr(tire.spec.materials[material], _TABLE[prop])
        out.setdefault(material, {})[_TABLE[prop]] = {
            "unit": table.unit, "temperature_unit": table.temperature_unit,
            "points": [[float(t), float(f * v)] for t, v in table.points]}
    return out


def fitted_tire(fit: Fit, out: Path, measurement_names: list[str] | None = None) -> dict:
    """The fitted tire's YAML mapping: `base:` the tire fitted from, its
    identified materials' tables scaled so that their value at the sample's
    temperature is the fit's, with a `source:` naming the experiment, the
    measurements and the fit, and a `characterization:` section with the
    identified values and the covariance of their logs."""
    e, tire = fit.experiment, fit.tire
    t_c = e.spec.temperature - 273.15
    pct = round(100 * fit.level)
    files = measurement_names or [Path(m.file).name for m in e.measurements.values()]
    factors = factors_of({(p.material, p.property): math.log(fit.values[p.name] / fit.base[p.name])
                          for p in fit.parameters})
    materials = scaled_tables(tire, factors)
    for material, tables in materials.items():
        found = []
        for p in fit.parameters:
            if p.material == material:
                lo, hi = fit.interval(p.name)
                found.append(f"{p.property.replace('_', ' ')} {fit.values[p.name]:.4g} {p.unit} "
                             f"[{lo:.4g}, {hi:.4g}]")
        held = [p.property.replace("_", " ") for p in fit.held if p.material == material
                and not any(q.material == material and q.property in COMBINATIONS for q in fit.parameters)]
        tables["source"] = (
            f"laser characterization '{e.spec.name}' ({Path(e.where).name}; measurements {', '.join(files)}), "
            f"bounded least squares (tirelab {__version__}): {'; '.join(found)} at {t_c:g} degC ({pct} % intervals); "
            f"the base tire's tables scaled to these values, their temperature dependence kept"
            + (f"; {' and '.join(held)} not identified, the base tire's" if held else "")
            + f". Base: {tire.spec.materials[material].source}")
    # what is carried forward: the statistical covariance and the grid's bias, as the intervals have it
    b = np.array([fit.grid_bias.get(p.name, 0.0) for p in fit.parameters])
    C = np.asarray(fit.covariance) + np.outer(b, b) if fit.parameters else np.zeros((0, 0))
    return {
        "base": _base_reference(tire, out),
        "name": f"{tire.name}_characterized",
        "description": f"{tire.spec.description}; thermal properties from the laser test '{e.spec.name}'",
        "materials": materials,
        "characterization": {
            "source": f"tirelab characterize {Path(e.where).name} --tire {tire.name} (tirelab {__version__})",
            "temperature": f"{t_c:g} degC",
            "level": fit.level,
            "parameters": [p.name for p in fit.parameters],
            "values": [float(fit.values[p.name]) for p in fit.parameters],
            "log_covariance": [[float(C[i, j]) for j in range(len(fit.parameters))] for i in range(len(fit.parameters))],
            "not_identified": [p.name for p in fit.held],
        },
    }


def write_fitted_tire(fit: Fit, path: Path) -> Path:
    """Writes the fitted tire (`fitted_tire`) to `path`, whole or not at all, and checks it loads."""
    path = Path(path)
    body = yaml.safe_dump(fitted_tire(fit, path), sort_keys=False, width=110, allow_unicode=True)
    header = (f"# The tire {fit.tire.name} with the thermal properties identified by a laser test\n"
              f"# ({fit.experiment.spec.name}). Written by `tirelab characterize`.\n")
    with written_whole(path) as tmp:
        tmp.write_text(header + body, encoding="utf-8")
        Tire.load(tmp)  # it must load as a tire: its base resolved from where it will be
    return path


def figure(fit: Fit, path: Path, pixels_per_camera: int = 5) -> Path:
    """Measured (dots) against fitted (lines) histories of a few pixels per
    camera (nearest the spot first, spread outwards), residuals below."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cams = list(fit.experiment.measurements.items())
    fig, axes = plt.subplots(2, len(cams), figsize=(6.0 * len(cams), 6.5), squeeze=False, sharex="col",
                             gridspec_kw={"height_ratios": [3, 1]})
    for c, (name, m) in enumerate(cams):
        r = np.hypot(m.pixels[:, 0], m.pixels[:, 1])
        order = np.argsort(r)
        pick = order[np.unique(np.linspace(0, len(order) - 1, min(pixels_per_camera, len(order))).round().astype(int))]
        top, bottom = axes[0, c], axes[1, c]
        for i in pick:
            label = f"({m.pixels[i, 0] * 1e3:.3g}, {m.pixels[i, 1] * 1e3:.3g}) mm"
            line, = top.plot(m.times, fit.fitted[name][:, i] - 273.15, lw=1.4, label=label)
            top.plot(m.times, m.values[:, i] - 273.15, ".", ms=2.5, color=line.get_color(), alpha=0.6)
            bottom.plot(m.times, m.values[:, i] - fit.fitted[name][:, i], ".", ms=2, color=line.get_color())
        top.set_title(f"{name} ({fit.experiment.spec.cameras[name].face} face): noise {fit.noise[name]:.2g} K, "
                      f"rms {fit.rms[name]:.2g} K", fontsize=10)
        top.set_ylabel("temperature [degC]")
        top.legend(fontsize=8, title="dots measured, lines fitted", title_fontsize=8)
        bottom.axhline(0.0, color="k", lw=0.6)
        bottom.set_ylabel("measured - fitted [K]")
        bottom.set_xlabel("t [s]")
    fig.suptitle(f"{fit.experiment.spec.name}: {', '.join(p.name for p in fit.parameters) or 'nothing'} identified",
                 fontsize=11)
    fig.tight_layout()
    path = Path(path)
    with written_whole(path) as tmp:
        fig.savefig(tmp, dpi=110, format=path.suffix.lstrip(".") or "png")
    plt.close(fig)
    return path


def sampled_tires(tire: Tire, samples: int, seed: int = 0) -> list[Tire]:
    """Tires drawn from a characterized tire's fit: the logs of its
    identified properties from the normal distribution of the fit's
    covariance, each material's tables scaled by the drawn factor."""
    c = tire.spec.characterization
    if c is None:
        from ..errors import ParameterError

        raise ParameterError(f"{tire.where}: no characterization section (write one with `tirelab characterize`)")
    rng = np.random.default_rng(seed)
    cov = np.asarray(c.log_covariance, float)
    draws = rng.multivariate_normal(np.zeros(len(c.parameters)), cov, size=samples, method="eigh") \
        if c.parameters else np.zeros((samples, 0))
    out = []
    for z in draws:
        factors = factors_of({tuple(name.split(".", 1)): float(v) for name, v in zip(c.parameters, z)})
        raw = dict(tire.raw)
        raw["materials"] = {**tire.raw["materials"]}
        for material, tables in scaled_tables(tire, factors).items():
            raw["materials"][material] = {**tire.raw["materials"][material], **tables}
        out.append(Tire(raw, where=f"{tire.where} (drawn from its characterization)", folder=tire.folder))
    return out


def propagate(tire: Tire, telemetry, samples: int = 20, seed: int = 0, **simulate) -> dict:
    """The fit's uncertainty carried to a thermal run: `simulate_thermal` of
    `samples` tires drawn from the characterization, and the spread of the
    window metrics (tread core) and layer peaks: mean, standard deviation,
    5 % and 95 % quantiles, and the nominal tire's value."""
    from ..thermal import simulate_thermal

    def metrics(t: Tire) -> dict[str, float]:
        s = simulate_thermal(t, telemetry, **simulate).summary()
        out = {f"{k}": v for k, v in s["window"].items() if k.endswith("[s]") and v is not None}
        out.update({f"{layer} peak[degC]": v["peak[degC]"] for layer, v in s["layers"].items()})
        return out

    nominal = metrics(tire)
    runs = [metrics(t) for t in sampled_tires(tire, samples, seed)]
    spread = {}
    for key, value in nominal.items():
        v = np.array([np.nan if r.get(key) is None else r[key] for r in runs], float)
        spread[key] = {"nominal": value, "mean": float(np.nanmean(v)), "std": float(np.nanstd(v, ddof=1)),
                       "q05": float(np.nanquantile(v, 0.05)), "q95": float(np.nanquantile(v, 0.95))}
    return spread
