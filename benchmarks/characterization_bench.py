"""The laser characterization's figures: one forward run of the shipped
experiment's model (nanoseconds per cell and step), and a whole fit of a
60 s experiment (the shipped one cut to its first 60 s: the laser on for
30 s; both cameras; all eight properties listed), on one core, with its
forward runs and peak memory. The measurements are synthetic, from a grid
twice as fine. Run: python benchmarks/characterization_bench.py"""

import os
import platform
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

import tirelab
from tirelab.characterization import Experiment, fit
from tirelab.characterization.synthetic import frames, points, synthesize
from tirelab.tire import Tire

SHIPPED = Path(tirelab.__file__).parent / "data" / "experiments" / "laser_rear_180.yaml"


def main():
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}")
    tire = Tire.load("rear_180_55_ZR17")
    with tempfile.TemporaryDirectory() as d:
        e = Experiment.load(SHIPPED)
        spec = e.spec.model_copy(update={"duration": 60.0, "laser": e.spec.laser.model_copy(update={"stop": 30.0}),
                                         "cameras": {n: c.model_copy(update={"file": str(Path(d) / f"{n}{Path(c.file).suffix}")})
                                                     for n, c in e.spec.cameras.items()}})
        e = Experiment(spec, "bench", Path(d))
        t = np.arange(0.0, 60.0 + 1e-9, 1.0)
        px = np.arange(-12.0, 12.0 + 1e-9, 1.0) * 1e-3
        liner = [[0, 0], [3e-3, 0], [0, 3e-3], [6e-3, 0], [0, 6e-3], [10e-3, 0]]
        layouts = {"tread": frames(t, px, px), "liner": points(t, liner)}
        synthesize(e.refined(), tire, layouts, {"tread": 0.15, "liner": 0.05},
                   {("tread", "conductivity"): 1.12, ("tread", "heat_capacity"): 0.92}, seed=1)
        e = Experiment(spec, "bench", Path(d))
        layers = e.laminate(tire)
        cams = {n: (m.times, m.pixels) for n, m in e.measurements.items()}
        cells = (len(e.edges(cams)) - 1) ** 2 * sum(l.cells for l in layers)
        e.run(layers)  # warm
        n, start = 5, time.perf_counter()
        for _ in range(n):
            e.run(layers)
        wall = (time.perf_counter() - start) / n
        steps = spec.duration / spec.grid.dt
        print(f"forward run, 60 s experiment: {cells} cells, about {steps:.0f} steps (and the ramps after the "
              f"switches): {wall:.3f} s, {wall / (cells * steps) * 1e9:.1f} ns per cell-step")
        start = time.perf_counter()
        r = fit(e, tire)
        wall_fit = time.perf_counter() - start
        print(r.report())
        print(f"fit of the 60 s experiment: {wall_fit:.1f} s wall, {r.runs} forward-run equivalents "
              f"({wall_fit / max(r.runs, 1):.3f} s each)")
    print(f"peak memory: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
