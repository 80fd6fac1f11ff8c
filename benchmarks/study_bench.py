"""Study benchmark: a sweep of RUNS rides of 60 s each (the Pre-Moto3 on a
straight at 12 m/s, 720 m, both tires coupled; a Latin hypercube of the
track temperature, so every run is its own case), ridden by the process
pool (all cores) and by a Dask LocalCluster of as many workers.

Figures: the wall time of the whole study; each run's ride time as
measured inside its worker (the ride alone); the parallel efficiency,
sum of ride times / (workers x wall); the store's and the scheduler's
overhead, (workers x wall - sum of ride times) / sum of ride times (what
is not riding: processes starting, cases sent, results stored); the Dask
wall time against the pool's; simulated seconds per wall second.

Run: .venv/bin/python benchmarks/study_bench.py [RUNS]   (default 200; `make bench` runs 40)
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from tirelab.study import Study
from tirelab.study.runner import ride_case


def timed_ride(where, case):
    """`ride_case`, with the ride's own wall time in its row."""
    start = time.perf_counter()
    row, channels = ride_case(where, case)
    return {**row, "bench.ride_wall[s]": time.perf_counter() - start}, channels


def sweep(folder: Path, runs: int, dask: str | None) -> dict:
    study = Study.from_dict({
        "name": "bench",
        "base": {"maneuver": {"kind": "straight", "length": "720 m", "speed": "12 m/s"}},
        "factors": {"weather.T_track": ["20 degC", "50 degC"]},
        "design": {"latin_hypercube": {"samples": runs, "seed": 1}},
    }, where=str(folder / "bench.yaml"))
    workers = os.cpu_count() or 1
    start = time.perf_counter()
    table = study.run(folder / ("dask" if dask else "pool"), workers=workers, dask=dask, ride=timed_ride)
    wall = time.perf_counter() - start
    ride = float(table["bench.ride_wall[s]"].sum())
    simulated = float(table["duration[s]"].sum())
    return {"runs": runs, "workers": workers, "wall[s]": round(wall, 2), "sum_of_rides[s]": round(ride, 2),
            "mean_ride[s]": round(ride / runs, 3), "parallel_efficiency": round(ride / (workers * wall), 3),
            "overhead[share of ride time]": round((workers * wall - ride) / ride, 4),
            "simulated_s_per_wall_s": round(simulated / wall, 2), "crashed": int(table["crashed"].sum())}


def main(runs: int) -> dict:
    folder = Path(tempfile.mkdtemp(prefix="tirelab-study-bench-"))
    try:
        pool = sweep(folder, runs, None)
        dask = sweep(folder, runs, "local")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return {"pool": pool, "dask_local": dask, "dask_wall / pool_wall": round(dask["wall[s]"] / pool["wall[s]"], 3)}


if __name__ == "__main__":
    print(json.dumps(main(int(sys.argv[1]) if len(sys.argv) > 1 else 200), indent=2))
