"""What the cameras saw: temperature histories at points (CSV) or camera
frames (NetCDF), as a Measurement in SI.

CSV: a time column `t [s]` (any time unit), then one column per point,
named by its position on the face from the spot's centre and the
temperature's unit, `x=2 mm y=0 mm [degC]` (x along the circumference, y
across the tread); `#` lines are comments.

NetCDF: a variable `temperature` over (`time`, `y`, `x`), with `units`
attributes on it and on the coordinates `time`, `x` and `y` (default s, m).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError, csv_problem
from ..files import written_whole
from ..units import split_label, to_si

_POSITION = re.compile(r"^\s*x\s*=\s*(?P<x>[-+0-9.eE]+)\s*(?P<xu>[^\s\d=]*)\s+y\s*=\s*(?P<y>[-+0-9.eE]+)\s*"
                       r"(?P<yu>[^\s\d=\[]*)\s*$")


@dataclass(frozen=True)
class Measurement:
    """One camera's record: frame times (s), pixel positions ((n, 2), m)
    and temperatures ((frames, n), K), with the file they came from."""

    file: str
    times: np.ndarray
    pixels: np.ndarray
    values: np.ndarray


def _checked(path: Path, times: np.ndarray, pixels: np.ndarray, values: np.ndarray, row_name: str) -> Measurement:
    if times.size < 2:
        raise ParameterError(f"{path}: {times.size} {row_name}s; a fit needs at least 2")
    bad = np.flatnonzero(~np.isfinite(times))
    if bad.size:
        raise ParameterError(f"{path}: {row_name} {bad[0]}: the time is not a number")
    back = np.flatnonzero(np.diff(times) <= 0)
    if back.size:
        i = back[0] + 1
        raise ParameterError(f"{path}: {row_name} {i} at t = {times[i]:g} s does not follow t = {times[i - 1]:g} s: "
                             "times must increase")
    if times[0] < 0:
        raise ParameterError(f"{path}: {row_name} 0 at t = {times[0]:g} s: times start at 0 (the experiment's start) "
                             "or later")
    nan = np.argwhere(~np.isfinite(values))
    if nan.size:
        r, c = nan[0]
        raise ParameterError(f"{path}: {row_name} {r} (t = {times[r]:g} s): pixel {c} at ({pixels[c, 0] * 1e3:g}, "
                             f"{pixels[c, 1] * 1e3:g}) mm is not a number")
    return Measurement(str(path), times, pixels, values)


def read_points_csv(path: Path) -> Measurement:
    import pandas as pd

    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (OSError, UnicodeDecodeError) as e:
        raise ParameterError(f"{path}: cannot read ({e})") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as e:
        raise ParameterError(f"{path}: {csv_problem(e)}") from None
    if frame.shape[1] < 2:
        raise ParameterError(f"{path}: needs a time column `t [s]` and one column per point")
    name, unit = split_label(frame.columns[0])
    if name != "t" or unit is None:
        raise ParameterError(f"{path}: column 0 '{frame.columns[0]}': the first column is the time, `t [s]`")
    try:
        times = to_si(pd.to_numeric(frame.iloc[:, 0], errors="coerce").to_numpy(float), unit, "s")
    except ValueError as e:
        raise ParameterError(f"{path}: column 0 '{frame.columns[0]}': {e}") from None
    pixels, columns = [], []
    for c, label in enumerate(frame.columns[1:], start=1):
        where, t_unit = split_label(label)
        m = _POSITION.match(where)
        if m is None or t_unit is None:
            raise ParameterError(f"{path}: column {c} '{label}' has no position: name a point's column "
                                 "`x=2 mm y=0 mm [degC]`")
        try:
            xy = [float(to_si(float(m[a]), m[u] or "m", "m")) for a, u in (("x", "xu"), ("y", "yu"))]
            values = to_si(pd.to_numeric(frame.iloc[:, c], errors="coerce").to_numpy(float), t_unit, "K")
        except ValueError as e:
            raise ParameterError(f"{path}: column {c} '{label}': {e}") from None
        pixels.append(xy)
        columns.append(values)
    return _checked(path, times, np.asarray(pixels), np.column_stack(columns), "row")


def read_frames_netcdf(path: Path, max_radius: float | None = None, stride: int = 1) -> Measurement:
    import xarray as xr

    try:
        ds = xr.open_dataset(path, decode_times=False)
    except (OSError, ValueError) as e:
        raise ParameterError(f"{path}: cannot read as NetCDF ({str(e).splitlines()[0] if str(e) else e})") from None
    with ds:
        if "temperature" not in ds:
            raise ParameterError(f"{path}: no variable 'temperature' (its variables: {', '.join(map(str, ds.data_vars))})")
        v = ds["temperature"]
        for dim in ("time", "y", "x"):
            if dim not in v.dims:
                raise ParameterError(f"{path}: variable 'temperature' has no dimension '{dim}' (it has "
                                     f"{', '.join(map(str, v.dims))}): frames are (time, y, x)")
            if dim not in ds.coords:
                raise ParameterError(f"{path}: coordinate '{dim}' is missing: the "
                                     f"{'frame times' if dim == 'time' else 'pixel positions'} are needed")
        extra = [d for d in v.dims if d not in ("time", "y", "x")]
        if extra:
            raise ParameterError(f"{path}: variable 'temperature' has the dimension(s) {', '.join(map(str, extra))} "
                                 "beyond (time, y, x)")
        v = v.transpose("time", "y", "x")

        def si(name, default):
            unit = ds[name].attrs.get("units", default) if name != "temperature" else v.attrs.get("units")
            if unit is None:
                raise ParameterError(f"{path}: {'variable' if name == 'temperature' else 'coordinate'} '{name}' has "
                                     f"no 'units' attribute (e.g. {'K or degC' if name == 'temperature' else 's' if name == 'time' else 'mm or m'})")
            try:
                return to_si(ds[name].values if name != "temperature" else v.values, unit,
                             {"time": "s", "x": "m", "y": "m", "temperature": "K"}[name])
            except ValueError as e:
                raise ParameterError(f"{path}: {name}: {e}") from None

        times, x, y, frames = si("time", None), si("x", None), si("y", None), si("temperature", None)
    for name, c in (("x", x), ("y", y)):
        if not np.all(np.isfinite(c)):
            raise ParameterError(f"{path}: coordinate '{name}' has positions that are not numbers")
    if x.size == 0 or y.size == 0:
        raise ParameterError(f"{path}: no pixels (x has {x.size}, y {y.size})")
    xs, ys = x[::stride], y[::stride]
    frames = frames[:, ::stride, ::stride]
    gx, gy = np.meshgrid(xs, ys)
    keep = np.ones(gx.shape, bool) if max_radius is None else np.hypot(gx, gy) <= max_radius
    if not keep.any():
        raise ParameterError(f"{path}: no pixel within max_radius {(max_radius or 0.0) * 1e3:g} mm of the spot")
    pixels = np.column_stack([gx[keep], gy[keep]])
    return _checked(path, times, pixels, frames[:, keep], "frame")


def read_measurement(path: Path, max_radius: float | None = None, stride: int = 1) -> Measurement:
    """A CSV of points or a NetCDF of frames, by its suffix."""
    if not path.exists():
        raise ParameterError(f"{path}: no such measurement file")
    if path.suffix.lower() in (".nc", ".nc4", ".netcdf"):
        return read_frames_netcdf(path, max_radius, stride)
    if path.suffix.lower() in (".csv", ".txt"):
        if max_radius is not None or stride != 1:
            raise ParameterError(f"{path}: max_radius and pixel_stride select pixels of a frame file (.nc), "
                                 "not points of a CSV")
        return read_points_csv(path)
    raise ParameterError(f"{path}: unknown measurement file type '{path.suffix}' (.csv of points, .nc of frames)")


def _mm(v: float) -> str:
    return f"{v * 1e3:.6g}"


def write_points_csv(path: Path, times: np.ndarray, pixels: np.ndarray, values: np.ndarray,
                     comment: str | None = None) -> Path:
    """Temperature histories (K) at points as the CSV `read_points_csv` reads (degC, mm)."""
    lines = [f"# {line}" for line in (comment or "").splitlines()]
    lines.append(",".join(["t [s]"] + [f"x={_mm(x)} mm y={_mm(y)} mm [degC]" for x, y in pixels]))
    for t, row in zip(times, values):
        lines.append(",".join([f"{t:.6g}"] + [f"{v - 273.15:.4f}" for v in row]))
    path = Path(path)
    with written_whole(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_frames_netcdf(path: Path, times: np.ndarray, x: np.ndarray, y: np.ndarray, frames: np.ndarray,
                        comment: str | None = None) -> Path:
    """Camera frames ((time, y, x), K) as the NetCDF `read_frames_netcdf` reads."""
    import xarray as xr

    ds = xr.Dataset({"temperature": (("time", "y", "x"), np.asarray(frames, np.float32), {"units": "K"})},
                    coords={"time": ("time", np.asarray(times), {"units": "s"}),
                            "x": ("x", np.asarray(x), {"units": "m", "long_name": "along the circumference"}),
                            "y": ("y", np.asarray(y), {"units": "m", "long_name": "across the tread"})},
                    attrs={"comment": comment or "", "Conventions": "CF-1.8"})
    path = Path(path)
    with written_whole(path) as tmp:
        ds.to_netcdf(tmp)
    return path
