"""Synthetic measurements: what an experiment's cameras would record on a
tire of known properties, with white noise; for designing a test before
running it, and for the round trips that check the fit."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..tire import Tire
from .experiment import Experiment, scaled
from .measurements import Measurement, write_frames_netcdf, write_points_csv


def points(times, pixels) -> dict:
    """A camera layout of single points: frame times (s), positions ((n, 2), m)."""
    return {"times": np.asarray(times, float), "pixels": np.asarray(pixels, float)}


def frames(times, x, y) -> dict:
    """A camera layout of frames: frame times (s), pixel columns x and rows y (m)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    gx, gy = np.meshgrid(x, y)
    return {"times": np.asarray(times, float), "pixels": np.column_stack([gx.ravel(), gy.ravel()]), "x": x, "y": y}


def synthesize(experiment: Experiment, tire: Tire, layouts: dict[str, dict], noise: dict[str, float],
               factors: dict[tuple[str, str], float] | None = None, seed: int = 0, write: bool = True,
               dt: float | None = None) -> dict[str, Measurement]:
    """Each camera's record of the experiment on `tire` with its
    (material, property) values multiplied by `factors`, plus white noise
    of `noise[camera]` K; written to the camera's file (CSV of points, or
    NetCDF of frames, by its suffix) when `write`. `dt`: the model's step
    (default the experiment's)."""
    truth = scaled(experiment.laminate(tire), factors or {})
    clean = experiment.run(truth, cameras={n: (l["times"], l["pixels"]) for n, l in layouts.items()}, dt=dt)
    rng = np.random.default_rng(seed)
    out = {}
    for name, layout in layouts.items():
        values = clean[name] + rng.normal(0.0, noise[name], clean[name].shape)
        path = Path(experiment.spec.cameras[name].file)
        path = path if path.is_absolute() else experiment.folder / path
        if write:
            note = (f"synthetic: tirelab laser experiment '{experiment.spec.name}' on {tire.name}"
                    f" x {factors or {}}, noise {noise[name]} K, seed {seed}")
            if "x" in layout:
                cube = values.reshape(len(layout["times"]), len(layout["y"]), len(layout["x"]))
                write_frames_netcdf(path, layout["times"], layout["x"], layout["y"], cube, comment=note)
            else:
                write_points_csv(path, layout["times"], layout["pixels"], values, comment=note)
        out[name] = Measurement(str(path), layout["times"], layout["pixels"], values)
    return out
