"""Writes the synthetic measurements of the shipped laser test
(python/tirelab/data/experiments/laser_rear_180.yaml): the tread camera's
frames (NetCDF, 1 Hz, 1 mm pixels over +-12 mm) and the liner camera's
points (CSV, 1 Hz), on the shipped rear tire with a tread 12 % more
conductive and 8 % less capacitive, computed on a grid three times as fine as
the experiment's (so that a fit sees model error as with real data), with white
noise. Run: python scripts/make_laser_test.py"""

from pathlib import Path

import numpy as np

from tirelab.characterization import Experiment
from tirelab.characterization.synthetic import frames, points, synthesize
from tirelab.tire import Tire

HERE = Path(__file__).resolve().parents[1] / "python" / "tirelab" / "data" / "experiments"
TRUTH = {("tread", "conductivity"): 1.12, ("tread", "heat_capacity"): 0.92}
NOISE = {"tread": 0.15, "liner": 0.05}

if __name__ == "__main__":
    e = Experiment.load(HERE / "laser_rear_180.yaml")
    fine = e.refined(3)
    t = np.arange(0.0, 120.0 + 1e-9, 1.0)
    px = np.arange(-12.0, 12.0 + 1e-9, 1.0) * 1e-3
    liner = [[0, 0], [3e-3, 0], [0, 3e-3], [6e-3, 0], [0, 6e-3], [10e-3, 0], [0, 10e-3], [15e-3, 0]]
    synthesize(fine, Tire.load("rear_180_55_ZR17"), {"tread": frames(t, px, px), "liner": points(t, liner)},
               NOISE, TRUTH, seed=2026)
    print("wrote", ", ".join(sorted(p.name for p in HERE.glob("laser_rear_180_*"))))
