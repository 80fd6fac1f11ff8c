"""What a study's table says about its factors: Sobol indices of a Sobol
design, and each factor's main effect."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..errors import ParameterError


def sobol_indices(design, table: pd.DataFrame, metric: str, *, resamples: int = 200, seed: int = 0) -> pd.DataFrame:
    """First-order (S1) and total (ST) Sobol indices of `metric` over the
    factors of a Sobol `design`, with their 95 % bootstrap half-widths
    (Saltelli 2002, Jansen's total-effect estimator: SALib's
    `sobol.analyze`), one row per factor. The table's rows must be the
    design's cases in order, each with the metric (a crashed or failed run
    leaves the estimator without its point: an error naming how many)."""
    from SALib.analyze import sobol

    if design.kind != "sobol":
        raise ParameterError(f"Sobol indices need a Sobol design (this study's is {design.kind})")
    if metric not in table:
        raise ParameterError(f"metric {metric!r}: not a column of the study's table")
    y = pd.to_numeric(table[metric], errors="coerce").to_numpy(float)
    if len(y) != len(design.values):
        raise ParameterError(f"metric {metric!r}: {len(y)} rows for the design's {len(design.values)} cases")
    missing = int((~np.isfinite(y)).sum())
    if missing:
        raise ParameterError(f"metric {metric!r}: {missing} of {len(y)} runs give no value (crashed or failed); "
                             f"Sobol indices need every run")
    second = bool(design.options.get("second_order", False))
    si = sobol.analyze(design.sobol_problem(), y, calc_second_order=second, num_resamples=resamples,
                       conf_level=0.95, print_to_console=False, seed=seed)
    return pd.DataFrame({"S1": si["S1"], "S1_conf": si["S1_conf"], "ST": si["ST"], "ST_conf": si["ST_conf"]},
                        index=pd.Index([r.path for r in design.ranges], name="factor"))


def main_effects(table: pd.DataFrame, factors: list[str], metric: str, sampled: bool = False) -> dict[str, pd.Series]:
    """Each factor's main effect on `metric`: the metric's mean at each of
    the factor's values over the other factors' (a factorial design's
    marginal means, by the values as given). For a `sampled` design the
    values are points, not levels, taken in SI: read them as a scatter."""
    out = {}
    y = pd.to_numeric(table.get(metric), errors="coerce") if metric in table else None
    if y is None:
        return out
    for f in factors:
        x = table[f"{f}[SI]"] if sampled and f"{f}[SI]" in table else table.get(f)
        if x is None:
            continue
        means = y.groupby(x.astype(str) if x.dtype == object else x).mean()
        if not sampled and f"{f}[SI]" in table:  # levels as given, in the order of their values
            order = table.groupby(x.astype(str))[f"{f}[SI]"].first().sort_values().index
            means = means.reindex(order)
        out[f] = means
    return out
