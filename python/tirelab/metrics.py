"""Thermal-window metrics of a run (tread core against the compound window)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .tire import LAYERS

LAYER_CHANNELS = tuple(f"T_{layer}" for layer in LAYERS) + ("T_inner_air",)
#: The figures of `window_summary`'s "window" (beside the channel's name).
WINDOW_KEYS = ("lower[degC]", "optimum[degC]", "upper[degC]", "warm_up_time[s]", "time_below[s]", "time_in[s]",
               "time_above[s]")


def window_summary(channels: pd.DataFrame, lower: float, optimum: float, upper: float,
                   channel: str = "T_tread_core", rounded: bool = True) -> dict:
    """Peak and mean per layer (degC), and for `channel`: warm-up time (first
    time it reaches `lower`, s from the start, None if never), and time spent
    below, in and above the window (s; each output interval counted by its
    mean temperature); rounded for reading, or not (`rounded=False`)."""
    round_ = round if rounded else (lambda x, digits: x)
    t = channels.index.to_numpy()
    out: dict = {"layers": {}}
    for name in LAYER_CHANNELS:
        v = channels[name].to_numpy()
        out["layers"][name] = {
            "peak[degC]": round_(float(v.max()) - 273.15, 3),
            "mean[degC]": round_(float(_time_mean(t, v)) - 273.15, 3),
            "final[degC]": round_(float(v[-1]) - 273.15, 3),
        }
    p = channels["p_inner_air_gauge"].to_numpy()
    out["p_inner_air_gauge"] = {"start[bar]": round_(float(p[0]) / 1e5, 4), "peak[bar]": round_(float(p.max()) / 1e5, 4),
                                "final[bar]": round_(float(p[-1]) / 1e5, 4)}
    core = channels[channel].to_numpy()
    reached = np.flatnonzero(core >= lower)
    mid = 0.5 * (core[1:] + core[:-1])
    dt = np.diff(t)
    out["window"] = {
        "channel": channel,
        "lower[degC]": round_(lower - 273.15, 2),
        "optimum[degC]": round_(optimum - 273.15, 2),
        "upper[degC]": round_(upper - 273.15, 2),
        "warm_up_time[s]": None if reached.size == 0 else round_(float(t[reached[0]] - t[0]), 3),
        "time_below[s]": round_(float(dt[mid < lower].sum()), 3),
        "time_in[s]": round_(float(dt[(mid >= lower) & (mid <= upper)].sum()), 3),
        "time_above[s]": round_(float(dt[mid > upper].sum()), 3),
    }
    return out


def _time_mean(t: np.ndarray, v: np.ndarray) -> float:
    if len(t) < 2:
        return float(v[0])
    return float(np.trapezoid(v, t) / (t[-1] - t[0]))
