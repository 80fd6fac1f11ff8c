"""Running a study: each case not yet in the store is ridden in a pool of
processes (all cores by default), its metrics and channels stored as soon
as it ends; a killed or interrupted study resumes with what is missing.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import re
import signal
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

import numpy as np
import pandas as pd

from ..errors import ParameterError
from .spec import Case, Study, build, label, version
from .store import Store



def metrics(result, laps: int | None = None) -> dict:
    """One tidy row of a ride, columns named with their units: per tire the
    tread core against the compound's window (warm-up time, time below / in
    / above), each layer's and the inner air's peak, final and time-mean,
    the mean grip factor, the gauge pressure's gain and the mean |Fx|,
    |Fy|; the vehicle's mean speed, largest roll, duration, lap time (laps
    ridden to the end), the crash; the work ledger's energy residual (of
    the work moved; NaN after a crash, whose ledger stops open). Not
    rounded."""
    from ..metrics import window_summary

    v = result.vehicle
    crashed = result.crashed is not None
    row: dict = {
        "crashed": crashed,
        "crash": str(result.crashed) if crashed else "",
        "duration[s]": float(v.index[-1] - v.index[0]) if len(v) else 0.0,
        "mean_speed[m/s]": float(v["speed"].mean()) if len(v) else math.nan,
        "max_abs_roll[deg]": float(np.degrees(v["roll"].abs().max())) if len(v) else math.nan,
    }
    if laps:
        row["lap_time[s]"] = math.nan if crashed else row["duration[s]"] / laps
    moved = sum(abs(w) for w in result.work.values())
    change = result.energy[1] - result.energy[0]
    row["energy_residual[-]"] = (math.nan if crashed or moved == 0
                                 else abs(change - sum(result.work.values())) / moved)
    for end in ("front", "rear"):
        tire = getattr(result, end)
        c, f = tire.channels, tire.forces
        if len(c) < 2:
            continue
        w = result.bike.tires[end].spec.window
        summary = window_summary(c, w.lower, w.optimum, w.upper, rounded=False)
        for k, x in summary["window"].items():
            if k != "channel":
                row[f"{end}.window.{k}"] = x
        for layer, stats in summary["layers"].items():
            for stat, x in stats.items():
                row[f"{end}.{layer}.{stat}"] = x
        p = c["p_inner_air_gauge"]
        row[f"{end}.pressure_gain[bar]"] = float(p.iloc[-1] - p.iloc[0]) / 1e5
        row[f"{end}.mean_grip[-]"] = float(f["grip"].mean())
        row[f"{end}.mean_abs_Fx[N]"] = float(f["Fx"].abs().mean())
        row[f"{end}.mean_abs_Fy[N]"] = float(f["Fy"].abs().mean())
    return row


def channels(result) -> pd.DataFrame:
    """The run's channels in one frame: the vehicle's and each tire's
    (`front.`, `rear.` before their names), SI, indexed by t."""
    parts = [result.vehicle.drop(columns=["t"], errors="ignore")]
    for end in ("front", "rear"):
        parts.append(getattr(result, end).channels.add_prefix(f"{end}."))
    out = pd.concat(parts, axis=1)
    out.index.name = "t"
    return out


def ride_case(where: str, case: Case):
    """Ride one case: (metrics row, channels)."""
    from ..vehicle import ride

    bike, maneuver, kwargs = build(case.resolved, where, label(case.values))
    result = ride(bike, maneuver, **kwargs)
    m = case.resolved["maneuver"]
    return metrics(result, m.get("laps", 1) if m["kind"] == "lap" else None), channels(result)


def _quiet():
    """A worker leaves Ctrl-C to the study (which stops the pool)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _worker(where: str, case: Case):
    try:
        return case.key, *ride_case(where, case), None
    except Exception as e:  # a run that fails is a row with its error, not a failed study
        return case.key, None, None, f"{type(e).__name__}: {e}".splitlines()[0]


def run(study: Study, folder, *, workers: int | None = None, progress=None) -> pd.DataFrame:
    """Ride every case of `study` not yet in the store at `folder` and
    return the study's table, one row per case in the design's order (its
    `attrs["ridden"]`: how many were ridden now). A run that fails is a row
    with its `error` (not stored: a rerun tries it again). `progress(done,
    total)` after each run. Ctrl-C stops the pool at once; what finished
    stays stored, and a rerun resumes."""
    if workers is not None and workers < 1:
        raise ParameterError(f"workers = {workers}: 1 or more")
    store = Store(folder)
    done = store.done()
    todo = [c for c in study.cases if c.key not in done]
    total, finished = len(study.cases), len(study.cases) - len(todo)
    errors: dict[str, str] = {}
    ridden = 0
    if progress:
        progress(finished, total)
    if todo:
        n = max(1, min(workers or os.cpu_count() or 1, len(todo)))
        pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"), initializer=_quiet)
        by_key = {c.key: c for c in todo}
        try:
            pending = {pool.submit(_worker, study.where, c) for c in todo}
            while pending:
                finished_now, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished_now:
                    key, row, ch, error = fut.result()
                    if error is None:
                        store.put(key, study.name, version(), _values(by_key[key]), row, ch)
                        ridden += 1
                    else:
                        errors[key] = error
                    finished += 1
                    if progress:
                        progress(finished, total)
        except BaseException:
            for p in list(getattr(pool, "_processes", {}).values()):
                p.terminate()
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        pool.shutdown()
    out = table(study, store, errors)
    out.attrs["ridden"] = ridden
    return out


def table(study: Study, store: Store, errors: dict | None = None) -> pd.DataFrame:
    """The rows of the study's cases in the design's order: the stored
    ones, and those that failed now with their `error`."""
    stored = store.rows([c.key for c in study.cases])
    rows = {r["key"]: r for r in stored.to_dict("records")}
    out = []
    for c in study.cases:
        if c.key in rows:
            out.append({**rows[c.key], "error": ""})
        elif errors and c.key in errors:
            out.append({"key": c.key, **_values(c), "error": errors[c.key]})
    return pd.DataFrame(out)


#: A string that gives a quantity: a number, then its unit.
_QUANTITY = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*\S")


def _values(case: Case) -> dict:
    """The case's resolved ride as columns: the factor values as given (and
    in SI where a quantity), the base's bike, maneuver, weather and start."""
    from ..units import ureg

    r = case.resolved
    out = {"bike": r["bike"]["name"], "maneuver": json.dumps(r["maneuver"], sort_keys=True),
           **{f"weather.{k}": v for k, v in r["weather"].items()},
           **{f"start.{k}": v for k, v in r["start"].items()}}
    for path, value in case.values.items():
        out[path] = value
        if isinstance(value, str) and _QUANTITY.match(value):
            try:
                out[f"{path}[SI]"] = float(ureg.Quantity(value).to_base_units().magnitude)
            except Exception:  # not a quantity pint knows: the value as given only
                pass
    return out
