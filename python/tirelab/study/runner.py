"""Running a study: each case not yet in the store is ridden in a pool of
processes (all cores by default), its metrics and channels stored as soon
as it ends; a killed or interrupted study resumes with what is missing.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

import numpy as np
import pandas as pd

from .spec import Case, Study, version
from .store import Store

LAYERS = ("tread_surface", "tread_core", "tread_base", "belt", "plies", "inner_liner")


def metrics(result, laps: int | None = None) -> dict:
    """One tidy row of a ride, columns named with their units: per tire the
    tread core against the compound's window (warm-up time, time below / in
    / above), each layer's peak, final and time-mean, the mean grip factor,
    the gauge pressure's gain and the mean |Fx|, |Fy|; the vehicle's mean
    speed, largest roll, duration (and lap time on laps), the crash; the
    energy residual of the work ledger (of the work moved)."""
    from ..metrics import window_summary

    v = result.vehicle
    row: dict = {
        "crashed": result.crashed is not None,
        "crash": str(result.crashed) if result.crashed else "",
        "duration[s]": float(v.index[-1] - v.index[0]),
        "mean_speed[m/s]": float(v["speed"].mean()),
        "max_abs_roll[deg]": float(np.degrees(v["roll"].abs().max())),
    }
    if laps:
        row["lap_time[s]"] = row["duration[s]"] / laps
    moved = sum(abs(w) for w in result.work.values())
    change = result.energy[1] - result.energy[0]
    row["energy_residual[-]"] = abs(change - sum(result.work.values())) / moved if moved > 0 else 0.0
    for end in ("front", "rear"):
        tire = getattr(result, end)
        c, f = tire.channels, tire.forces
        w = result.bike.tires[end].spec.window
        summary = window_summary(c, w.lower, w.optimum, w.upper)
        for k, x in summary["window"].items():
            if k != "channel":
                row[f"{end}.window.{k}"] = x
        for layer in LAYERS:
            for stat, x in summary["layers"][f"T_{layer}"].items():
                row[f"{end}.T_{layer}.{stat}"] = x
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


def ride_case(study: Study, case: Case):
    """Ride one case: (metrics row, channels)."""
    from ..vehicle import ride

    bike, maneuver, kwargs = study.build(case)
    result = ride(bike, maneuver, **kwargs)
    laps = case.resolved["maneuver"].get("laps", 1) if case.resolved["maneuver"]["kind"] == "lap" else None
    return metrics(result, laps), channels(result)


def _worker(study_where: str, study_raw: dict, index: int):
    study = Study.from_dict(study_raw, where=study_where, validate=False)
    case = study.cases[index]
    return index, *ride_case(study, case)


def run(study: Study, folder, *, workers: int | None = None, progress=None) -> pd.DataFrame:
    """Ride every case of `study` not yet in the store at `folder` and
    return the study's table, one row per case in the design's order.
    `progress(done, total)` after each run. Ctrl-C stops the pool; what
    finished stays stored."""
    store = Store(folder)
    done = store.done()
    todo = [i for i, c in enumerate(study.cases) if c.key not in done]
    total, finished = len(study.cases), len(study.cases) - len(todo)
    if progress:
        progress(finished, total)
    if todo:
        n = max(1, min(workers or os.cpu_count() or 1, len(todo)))
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=n, mp_context=ctx) as pool:
            pending = {pool.submit(_worker, study.where, study.raw, i) for i in todo}
            try:
                while pending:
                    finished_now, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for fut in finished_now:
                        i, row, ch = fut.result()
                        case = study.cases[i]
                        store.put(case.key, study.name, version(), _values(case), row, ch)
                        finished += 1
                        if progress:
                            progress(finished, total)
            except BaseException:
                for fut in pending:
                    fut.cancel()
                raise
    return table(study, store)


def table(study: Study, store: Store) -> pd.DataFrame:
    """The stored rows of the study's cases, in the design's order."""
    return store.rows([c.key for c in study.cases])


def _values(case: Case) -> dict:
    """The case's factor values as columns: as given, and in SI where a quantity."""
    from ..units import ureg

    out = {}
    for path, value in case.values.items():
        out[path] = value if isinstance(value, (int, float, bool)) else str(value)
        if isinstance(value, str):
            try:
                q = ureg.Quantity(value)
            except Exception:
                continue
            if not q.dimensionless or q.units != ureg.dimensionless:
                out[f"{path}[SI]"] = float(q.to_base_units().magnitude) if math.isfinite(q.magnitude) else None
    return out
