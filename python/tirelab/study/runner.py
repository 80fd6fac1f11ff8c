"""Running a study: each case not yet in the store is ridden in a pool of
processes (all cores by default) or on a Dask cluster, its metrics and
channels stored as soon as it ends; a killed or interrupted study resumes
with what is missing. An optimization asks its cases of Optuna batch by
batch (designs module).
"""

from __future__ import annotations

import gc
import json
import logging
import math
import multiprocessing
import os
import re
import signal
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

import numpy as np
import pandas as pd

from ..errors import ParameterError, TirelabError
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


def metric_names(laps: bool = False) -> list[str]:
    """The columns `metrics` gives a ride (those of a lap with `laps`):
    what an optimization's objectives and constraints may name."""
    from ..metrics import LAYER_CHANNELS, WINDOW_KEYS

    names = ["crashed", "crash", "duration[s]", "mean_speed[m/s]", "max_abs_roll[deg]"]
    names += ["lap_time[s]"] if laps else []
    names += ["energy_residual[-]"]
    for end in ("front", "rear"):
        names += [f"{end}.window.{k}" for k in WINDOW_KEYS]
        names += [f"{end}.{layer}.{stat}" for layer in LAYER_CHANNELS for stat in ("peak[degC]", "mean[degC]", "final[degC]")]
        names += [f"{end}.{k}" for k in ("pressure_gain[bar]", "mean_grip[-]", "mean_abs_Fx[N]", "mean_abs_Fy[N]")]
    return names


def ride_case(where: str, case: Case):
    """Ride one case: (metrics row, channels). What `run` does with each
    case unless it is given another function of the same form."""
    from ..vehicle import ride

    bike, maneuver, kwargs = build(case.resolved, where, label(case.values))
    result = ride(bike, maneuver, **kwargs)
    m = case.resolved["maneuver"]
    return metrics(result, m.get("laps", 1) if m["kind"] == "lap" else None), channels(result)


def _quiet():
    """A worker leaves Ctrl-C to the study (which stops the pool)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _worker(ride, where: str, case: Case):
    try:
        return case.key, *ride(where, case), None
    except Exception as e:  # a run that fails is a row with its error, not a failed study
        return case.key, None, None, f"{type(e).__name__}: {e}".splitlines()[0]


class Riders:
    """Where the cases are ridden: a pool of processes on this machine
    (`dask=None`), or Dask distributed: `"local"` starts a LocalCluster of
    `workers` processes on loopback, `"tcp://host:port"` joins a running
    scheduler. `ridden(cases)` yields each case's (key, row, channels,
    error) as it ends. Leaving the block by an exception (Ctrl-C) stops
    every run at once."""

    def __init__(self, workers: int | None = None, dask: str | None = None, ride=None):
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ParameterError(f"workers = {workers!r}: 1 or more")
        if dask is not None and dask != "local" and not re.match(r"^(tcp|tls|inproc|ucx)://\S+$", dask):
            raise ParameterError(f"--dask {dask!r}: 'local' or a scheduler's address, tcp://HOST:PORT")
        self.workers, self.dask, self.ride = workers or os.cpu_count() or 1, dask, ride or ride_case
        self._pool = self._client = self._cluster = None

    def __enter__(self):
        if self.dask is None:
            self._pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=_quiet)
            return self
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ParameterError("--dask: the distributed package is not installed (pip install 'dask[distributed]')") from None
        try:
            if self.dask == "local":
                self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                             host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR)
                self._client = Client(self._cluster)
            else:
                self._client = Client(self.dask, timeout="5s")
        except OSError as e:
            self.__exit__(None, None, None)
            raise ParameterError(f"--dask {self.dask}: cannot reach the scheduler ({str(e).splitlines()[0]})") from None
        return self

    def __exit__(self, kind, value, tb):
        if self._pool is not None:
            if kind is not None:  # stop at once: what finished is stored, the rest is ridden again on a rerun
                for p in list(getattr(self._pool, "_processes", {}).values()):
                    p.terminate()
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
            gc.collect()  # the pool's queues and locks released now, not at an exit that may not run them
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        return False

    def ridden(self, where: str, cases: list[Case]):
        if self._pool is not None:
            futures = [self._pool.submit(_worker, self.ride, where, c) for c in cases]
            try:
                for fut in as_completed(futures):
                    yield fut.result()
            except BrokenProcessPool:
                raise TirelabError("a study worker process died (killed, or out of memory); what finished is stored: "
                                   "run the study again to resume") from None
            return
        from distributed import as_completed as dask_completed

        futures = [self._client.submit(_worker, self.ride, where, c, pure=False) for c in cases]
        try:
            for fut in dask_completed(futures):
                try:
                    yield fut.result()
                except Exception as e:  # a worker lost (KilledWorker), not a ride's failure (`_worker` catches those)
                    raise TirelabError(f"--dask {self.dask}: a worker died ({type(e).__name__}); what finished is "
                                       f"stored: run the study again to resume") from None
        finally:
            self._client.cancel(futures)


def run(study: Study, folder, *, workers: int | None = None, dask: str | None = None, progress=None,
        ride=None) -> pd.DataFrame:
    """Ride every case of `study` not yet in the store at `folder` and
    return the study's table, one row per case in the design's order (its
    `attrs["ridden"]`: how many were ridden now); write it to the folder's
    `table.csv`, and the study to its `study.json`. A run that fails is a
    row with its `error` (not stored: a rerun tries it again). `progress(done,
    total)` after each run. Ctrl-C stops every run at once; what finished
    stays stored, and a rerun resumes. Where the cases ride: `Riders`.
    `ride(where, case) -> (metrics row, channels frame)` rides a case
    (`ride_case` unless given; a module-level function, to reach the
    processes)."""
    riders = Riders(workers, dask, ride)
    with riders:  # a cluster that cannot be reached: nothing written
        store = Store(folder)
        store.write_json("study.json", describe(study))
        if study.design.kind == "optimize":
            out = optimize(study, store, riders, progress)
        else:
            out = _run_cases(study, store, riders, progress)
    store.write_table(out)
    return out


def _run_cases(study: Study, store: Store, riders: Riders, progress) -> pd.DataFrame:
    done = store.done()
    todo = list({c.key: c for c in study.cases if c.key not in done}.values())  # a design may repeat a case
    total, finished = len(todo) + len(done & {c.key for c in study.cases}), len(done & {c.key for c in study.cases})
    errors: dict[str, str] = {}
    by_key = {c.key: c for c in todo}
    if progress:
        progress(finished, total)
    for key, row, ch, error in riders.ridden(study.where, todo):
        if error is None:
            store.put(key, study.name, version(), _values(by_key[key]), row, ch)
        else:
            errors[key] = error
        finished += 1
        if progress:
            progress(finished, total)
    out = table(study, store, errors)
    out.attrs["ridden"] = len(todo) - len(errors)
    return out


def optimize(study: Study, store: Store, riders: Riders, progress) -> pd.DataFrame:
    """An optimization (designs module): batches of trials asked of Optuna's
    sampler, each ridden (or found stored) and told back in the order
    asked; the table has a row per trial, its number, whether it meets the
    constraints and whether it is on the Pareto front of the feasible
    trials (the best, for one objective). A trial whose ride crashed or
    failed is told as failed: the sampler learns nothing from it."""
    import optuna

    from .spec import case as make_case

    d = study.design
    o = d.options
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    names = list(d.objectives)
    kind = "tpe" if o["sampler"] == "auto" else o["sampler"]
    sampler = {"tpe": lambda: optuna.samplers.TPESampler(seed=o["seed"]),
               "nsga2": lambda: optuna.samplers.NSGAIISampler(seed=o["seed"], population_size=max(4, o["batch"])),
               "random": lambda: optuna.samplers.RandomSampler(seed=o["seed"])}[kind]()
    ostudy = optuna.create_study(directions=[d.objectives[n] for n in names], sampler=sampler)
    total, asked, ridden = o["trials"], 0, 0
    rows: list[dict] = []
    if progress:
        progress(0, total)
    while asked < total:
        trials = [ostudy.ask() for _ in range(min(o["batch"], total - asked))]
        cases, errors = [], {}
        for t in trials:
            values = _suggest(t, d)
            try:
                cases.append(make_case(study.base, values, study.where))
            except ParameterError as e:  # a combination that cannot ride (each factor alone was checked at load)
                cases.append(Case(values=values, resolved={}, key=f"unbuilt-{t.number}"))
                errors[cases[-1].key] = str(e)
        done = store.done()
        todo = list({c.key: c for c in cases if c.key not in done and c.key not in errors}.values())
        for key, row, ch, error in riders.ridden(study.where, todo):
            if error is None:
                store.put(key, study.name, version(), _values(next(c for c in todo if c.key == key)), row, ch)
                ridden += 1
            else:
                errors[key] = error
        stored = {r["key"]: r for r in store.rows([c.key for c in cases]).to_dict("records")}
        for t, c in zip(trials, cases):
            row = {"trial": t.number, **(stored.get(c.key) or {"key": c.key, **(_values(c) if c.resolved else c.values)}),
                   "error": errors.get(c.key, "")}
            values = [row.get(n, math.nan) for n in names]
            measured = [row.get(m) for m, _, _ in d.constraints]
            ok = (not row["error"] and not row.get("crashed") and all(_finite(x) for x in values)
                  and all(_finite(x) for x in measured))  # a constraint's metric without a value: not told
            if ok:
                violations = [(x - v if op == "<=" else v - x) for x, (_, op, v) in zip(measured, d.constraints)]
                for i, x in enumerate(violations):  # feasible where <= 0, as Optuna's samplers read them
                    t.set_constraint(f"c{i}", x)
                ostudy.tell(t, values)
                row["feasible"] = all(x <= 0 for x in violations)
            else:
                ostudy.tell(t, state=optuna.trial.TrialState.FAIL)
                row["feasible"] = False
            rows.append(row)
        asked += len(trials)
        if progress:
            progress(asked, total)
    out = pd.DataFrame(rows)
    out["pareto"] = _pareto(out, d.objectives)
    out.attrs["ridden"] = ridden
    return out


def _suggest(trial, d) -> dict:
    """A trial's factor values: a number in each range (whole for a range of
    whole numbers), one of each factor's choices."""
    values = {r.path: r.value(trial.suggest_int(r.path, int(r.low), int(r.high)) if r.integer
                              else trial.suggest_float(r.path, r.low, r.high)) for r in d.ranges}
    values.update({path: trial.suggest_categorical(path, choices) for path, choices in d.choices.items()})
    return values


def _finite(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _pareto(rows: pd.DataFrame, objectives: dict) -> list[bool]:
    """Which feasible rows no other feasible row dominates (at least as
    good in every objective, better in one)."""
    if rows.empty:
        return []
    sign = np.array([1.0 if d == "minimize" else -1.0 for d in objectives.values()])
    feasible = rows["feasible"].to_numpy(bool)
    f = np.where(feasible[:, None], rows[list(objectives)].to_numpy(float) * sign, np.inf) if feasible.any() \
        else np.full((len(rows), len(objectives)), np.inf)
    out = []
    for i in range(len(rows)):
        if not feasible[i]:
            out.append(False)
            continue
        dominated = ((f <= f[i]).all(axis=1) & (f < f[i]).any(axis=1)).any()
        out.append(not bool(dominated))
    return out


def describe(study: Study) -> dict:
    """What a study's folder records of it (the report reads it)."""
    return {"name": study.name, "description": study.description, "file": study.where,
            "factors": list(study.factors) or sorted({p for c in study.cases for p in c.values}),
            "design": study.design.describe(), "keys": [c.key for c in study.cases], "tirelab": version()}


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
