"""The report's PNG figures (matplotlib), and the analysis they share with
the page."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..errors import ParameterError  # noqa: E402
from .results import StudyResults  # noqa: E402

LAYERS = ("T_tread_surface", "T_tread_core", "T_tread_base")
STYLE = {"T_tread_surface": ":", "T_tread_core": "-", "T_tread_base": "--"}


def sobol_table(r: StudyResults) -> dict[str, pd.DataFrame]:
    """The Sobol indices of each headline metric of a Sobol design (those
    every run gives a value of)."""
    from ..study.designs import Design
    from ..study.sensitivity import sobol_indices

    if r.kind != "sobol":
        return {}
    design = Design.from_description(r.study["design"], len(r.study.get("keys", [])))
    out = {}
    for m in r.headline():
        try:
            out[m] = sobol_indices(design, r.table, m)
        except ParameterError:  # a crashed or failed run: no indices for this metric
            continue
    return out


def write_all(r: StudyResults, chosen: list[str], folder: Path) -> list[str]:
    """The figures into `folder`; their names."""
    if chosen and any(f"{end}.T_tread_core" in r.channels(chosen[0]) for end in ("front", "rear")):
        temperatures(r, chosen, folder / "temperatures.png")
        if len(chosen) >= 2:
            pair(r, chosen[:2], folder / "pair.png")
    effects(r, folder / "effects.png")
    indices = sobol_table(r)
    if indices:
        sobol(indices, folder / "sobol.png")
    if r.kind == "optimize":
        pareto(r, folder / "pareto.png")
    return sorted(p.name for p in folder.glob("*.png"))


def temperatures(r: StudyResults, chosen: list[str], path: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    for ax, end in zip(axes, ("front", "rear")):
        for i, (lo, hi) in enumerate(r.windows(end, chosen)):  # more than one where a factor changes the compound
            ax.axhspan(lo, hi, color="tab:green", alpha=0.12, label="window (tread core)" if i == 0 else None)
        for i, key in enumerate(chosen):
            ch = r.channels(key)
            for layer in LAYERS:
                if f"{end}.{layer}" in ch:
                    ax.plot(ch.index, ch[f"{end}.{layer}"] - 273.15, STYLE[layer], color=f"C{i % 10}",
                            lw=1.6 if layer == "T_tread_core" else 0.9,
                            label=r.label(key) if layer == "T_tread_core" else None)
        ax.set_title(f"{end} tire: tread surface (dotted), core (solid), base (dashed)", fontsize=9)
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("temperature [degC]")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"study {r.name}: layer temperatures")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def pair(r: StudyResults, keys: list[str], path: Path) -> None:
    """Two runs in the source paper's style (its Figs 6a, 7, 8): the rear
    tread surface, core and base against time, the first run solid, the
    second dashed, with a zoom on the last fifth of the time both ride."""
    fig, ax = plt.subplots(figsize=(9, 5.2))
    zoom = ax.inset_axes([0.58, 0.08, 0.4, 0.38])
    t_end = np.inf
    for style, key in zip(("-", "--"), keys):
        ch = r.channels(key)
        t_end = min(t_end, float(ch.index[-1]))
        for i, layer in enumerate(LAYERS):
            name = f"rear.{layer}"
            if name not in ch:
                continue
            y = ch[name] - 273.15
            label = f"{layer.removeprefix('T_').replace('_', ' ')}, {r.label(key)}"
            ax.plot(ch.index, y, style, color=f"C{i}", lw=1.3, label=label)
            zoom.plot(ch.index, y, style, color=f"C{i}", lw=1.1)
    zoom.set_xlim(0.8 * t_end, t_end)
    lines = [l for l in zoom.get_lines()]
    if lines:
        y = np.concatenate([np.asarray(l.get_ydata())[(np.asarray(l.get_xdata()) >= 0.8 * t_end)
                                                      & (np.asarray(l.get_xdata()) <= t_end)] for l in lines])
        if y.size:
            pad = 0.05 * (y.max() - y.min() + 1e-9)
            zoom.set_ylim(y.min() - pad, y.max() + pad)
    zoom.grid(alpha=0.3)
    zoom.tick_params(labelsize=7)
    ax.indicate_inset_zoom(zoom, edgecolor="0.5")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("rear tire temperature [degC]")
    ax.set_title(f"study {r.name}: rear tread layers, {r.label(keys[0])} (solid) against {r.label(keys[1])} (dashed)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def effects(r: StudyResults, path: Path) -> None:
    from ..study.sensitivity import main_effects

    metrics, factors = r.headline()[:3], r.factors[:6]
    if not metrics or not factors:
        return
    fig, axes = plt.subplots(len(metrics), len(factors), figsize=(3.2 * len(factors) + 1, 2.6 * len(metrics)),
                             squeeze=False, sharey="row")
    ok = r.ok()
    for i, m in enumerate(metrics):
        e = main_effects(ok, factors, m, sampled=r.sampled)
        for j, f in enumerate(factors):
            ax = axes[i][j]
            if f in e:
                x = e[f].index
                sampled = r.sampled
                ax.plot(range(len(x)) if x.dtype == object else x, e[f].to_numpy(), "o" if sampled else "o-", ms=3 if sampled else 5)
                if x.dtype == object:
                    ax.set_xticks(range(len(x)), x, fontsize=7, rotation=20)
            if i == len(metrics) - 1:
                ax.set_xlabel(f, fontsize=8)
            if j == 0:
                ax.set_ylabel(m, fontsize=7)
            ax.grid(alpha=0.3)
    fig.suptitle(f"study {r.name}: factor effects")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def sobol(indices: dict[str, pd.DataFrame], path: Path) -> None:
    fig, axes = plt.subplots(1, len(indices), figsize=(4.5 * len(indices), 3.8), squeeze=False, sharey=True)
    for ax, (metric, si) in zip(axes[0], indices.items()):
        x = np.arange(len(si))
        ax.bar(x - 0.2, si["S1"], 0.4, yerr=si["S1_conf"], label="S1 (first order)")
        ax.bar(x + 0.2, si["ST"], 0.4, yerr=si["ST_conf"], label="ST (total)")
        ax.set_xticks(x, si.index, fontsize=7, rotation=15)
        ax.set_title(metric, fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def pareto(r: StudyResults, path: Path) -> None:
    names = list(r.study["design"].get("objectives", {}))
    t = r.table
    if not names or not all(n in t for n in names):
        return
    x, y = names[0], names[1] if len(names) > 1 else "trial"
    feasible = t["feasible"].astype(bool)
    front = t["pareto"].astype(bool)
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    ax.scatter(t[~feasible][x], t[~feasible][y], c="0.75", s=12, label="infeasible or failed")
    ax.scatter(t[feasible & ~front][x], t[feasible & ~front][y], s=14, label="feasible")
    f = t[front].sort_values(x)
    ax.plot(f[x], f[y], "o-", color="tab:red", ms=6, label="Pareto front" if len(names) > 1 else "best")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
