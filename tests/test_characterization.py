"""Thermal characterization from laser heating: measurement files, the
experiment's description, the fit's round trip and its intervals, what an
experiment cannot identify, the fitted tire and its uncertainty carried
forward, and bad input."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from tirelab.characterization import Experiment, fit, read_measurement, write_frames_netcdf, write_points_csv
from tirelab.characterization.output import fitted_tire, sampled_tires, write_fitted_tire
from tirelab.characterization.synthetic import points, synthesize
from tirelab.errors import ParameterError
from tirelab.tire import Tire

TIRE = Tire.load("rear_180_55_ZR17")
TREAD = (("tread", "conductivity"), ("tread", "heat_capacity"))
#: A small, quick experiment: 30 s, coarse cells (a forward run takes milliseconds).
SMALL_GRID = {"half_width": "20 mm", "in_plane_cell": "1 mm", "in_plane_growth": 1.3, "surface_cell_depth": "0.1 mm",
              "depth_growth": 1.5, "max_cell_depth": "0.8 mm", "dt": "0.5 s"}


def experiment(folder, cameras=None, **changes) -> dict:
    raw = {"name": "small", "source": "a test's synthetic experiment", "temperature": "25 degC",
           "laser": {"power": "0.5 W", "absorptivity": 0.9, "radius": "2.5 mm", "start": "0 s", "stop": "20 s"},
           "duration": "30 s",
           "faces": {"outer": {"convection": "8 W/(m^2*K)", "emissivity": 0.95},
                     "inner": {"convection": "3 W/(m^2*K)", "emissivity": 0.95}},
           "cameras": cameras or {"tread": {"face": "outer", "file": "tread.csv"}},
           "grid": dict(SMALL_GRID),
           "fit": {"parameters": ["tread.conductivity", "tread.heat_capacity"]}}
    for dotted, value in changes.items():
        node = raw
        *path, last = dotted.split(".")
        for key in path:
            node = node[key]
        node[last] = value
    path = folder / "experiment.yaml"
    path.write_text(yaml.safe_dump(raw))
    return raw


TIMES = np.arange(0.0, 30.0 + 1e-9, 0.5)
PIXELS = [[0, 0], [2e-3, 0], [0, 2e-3], [4e-3, 0], [0, 4e-3], [6e-3, 6e-3]]


def synthetic(folder, factors, noise=0.2, seed=0, **changes) -> Experiment:
    experiment(folder, **changes)
    e = Experiment.load(folder / "experiment.yaml")
    synthesize(e, TIRE, {"tread": points(TIMES, PIXELS)}, {"tread": noise}, dict(factors), seed=seed)
    return Experiment.load(folder / "experiment.yaml")


# -- measurement files ------------------------------------------------------------------------------------------------

def test_points_and_frames_read_back_as_written(tmp_path):
    t = np.array([0.0, 0.5, 1.0])
    px = np.array([[0.0, 0.0], [2e-3, -1e-3]])
    v = 300.0 + np.arange(6.0).reshape(3, 2)
    m = read_measurement(write_points_csv(tmp_path / "p.csv", t, px, v, comment="a test"))
    assert np.allclose(m.times, t) and np.allclose(m.pixels, px) and np.allclose(m.values, v, atol=1e-4)
    x, y = np.array([0.0, 1e-3, 2e-3]), np.array([-1e-3, 0.0])
    cube = 300.0 + np.arange(18.0).reshape(3, 2, 3)
    m = read_measurement(write_frames_netcdf(tmp_path / "f.nc", t, x, y, cube))
    assert m.values.shape == (3, 6)
    # pixel (x, y) = (2 mm, 0): row 1, column 2
    k = int(np.flatnonzero((m.pixels[:, 0] == 2e-3) & (m.pixels[:, 1] == 0.0))[0])
    assert np.allclose(m.values[:, k], cube[:, 1, 2], atol=1e-4)
    near = read_measurement(tmp_path / "f.nc", max_radius=1.5e-3)
    assert len(near.pixels) == 4  # (0, -1), (1, -1), (0, 0), (1, 0) mm; (2, y) mm are beyond
    assert np.all(np.hypot(*near.pixels.T) <= 1.5e-3)


def test_a_points_csv_takes_units_and_positions_from_its_header(tmp_path):
    p = tmp_path / "p.csv"
    p.write_text("# a comment\nt [ms],x=0 mm y=0 mm [degC],x=0.2 cm y=-1 mm [K]\n0,25,300\n500,26,301\n")
    m = read_measurement(p)
    assert np.allclose(m.times, [0.0, 0.5])
    assert np.allclose(m.pixels, [[0, 0], [2e-3, -1e-3]])
    assert np.allclose(m.values, [[298.15, 300.0], [299.15, 301.0]])


@pytest.mark.parametrize("text, says", [
    ("t [s],T1 [degC]\n0,25\n1,26\n", "p.csv: column 1 'T1 [degC]' has no position"),
    ("t [s],x=0 mm y=0 mm\n0,25\n1,26\n", "p.csv: column 1 'x=0 mm y=0 mm' has no position"),
    ("t [s],x=0 mm y=0 mm [degC]\n0,25\n2,26\n1,27\n", "p.csv: row 2 at t = 1 s does not follow t = 2 s"),
    ("t [s],x=0 mm y=0 mm [degC]\n0,25\n1,\n", "p.csv: row 1 (t = 1 s): pixel 0 at (0, 0) mm is not a number"),
    ("time,x=0 mm y=0 mm [degC]\n0,25\n1,26\n", "p.csv: column 0 'time': the first column is the time"),
    ("t [s],x=0 mm y=0 mm [furlong]\n0,25\n1,26\n", "p.csv: column 1 'x=0 mm y=0 mm [furlong]': unit 'furlong' is not a unit of [temperature]"),
])
def test_a_bad_points_csv_is_one_line_naming_file_and_column_or_row(tmp_path, text, says):
    (tmp_path / "p.csv").write_text(text)
    with pytest.raises(ParameterError) as e:
        read_measurement(tmp_path / "p.csv")
    assert says in str(e.value) and "\n" not in str(e.value)


def test_a_bad_frames_file_is_one_line_naming_file_and_frame_or_key(tmp_path):
    import xarray as xr

    t, x, y = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1e-3]), np.array([0.0, 1e-3])
    cube = np.full((3, 2, 2), 300.0)
    cube[1, 0, 1] = np.nan
    write_frames_netcdf(tmp_path / "nan.nc", t, x, y, cube)
    with pytest.raises(ParameterError, match=r"nan.nc: frame 1 \(t = 1 s\): pixel 1 at \(1, 0\) mm is not a number"):
        read_measurement(tmp_path / "nan.nc")
    write_frames_netcdf(tmp_path / "back.nc", t[::-1], x, y, np.full((3, 2, 2), 300.0))
    with pytest.raises(ParameterError, match=r"back.nc: frame 1 at t = 1 s does not follow t = 2 s"):
        read_measurement(tmp_path / "back.nc")
    xr.Dataset({"temperature": (("time", "y", "x"), np.full((3, 2, 2), 300.0), {"units": "K"})},
               coords={"time": t}).to_netcdf(tmp_path / "nopos.nc")
    with pytest.raises(ParameterError, match=r"nopos.nc: coordinate 'y' is missing: the pixel positions"):
        read_measurement(tmp_path / "nopos.nc")
    xr.Dataset({"temperature": (("time", "y", "x"), np.full((3, 2, 2), 300.0), {"units": "K"})},
               coords={"time": ("time", t, {"units": "s"}), "x": x, "y": y}).to_netcdf(tmp_path / "nounit.nc")
    with pytest.raises(ParameterError, match=r"nounit.nc: coordinate 'x' has no 'units' attribute"):
        read_measurement(tmp_path / "nounit.nc")
    xr.Dataset({"temperature": (("time", "y", "x", "band"), np.full((3, 2, 2, 2), 300.0), {"units": "K"})},
               coords={"time": ("time", t, {"units": "s"}), "x": ("x", x, {"units": "m"}),
                       "y": ("y", y, {"units": "m"})}).to_netcdf(tmp_path / "band.nc")
    with pytest.raises(ParameterError, match=r"band.nc: variable 'temperature' has the dimension\(s\) band"):
        read_measurement(tmp_path / "band.nc")


@pytest.mark.parametrize("change, says", [
    ({"laser.power": "0 W"}, "key 'laser.power': Input should be greater than 0"),
    ({"laser.radius": "25 mm"}, "the spot is larger than the sample (grid.half_width 20 mm)"),
    ({"laser.stop": "0 s"}, "key 'laser.stop'"),
    ({"faces.outer.emissivity": 1.5}, "key 'faces.outer.emissivity'"),
    ({"fit.parameters": ["tread.conductance"]}, "fit.parameters.0 'tread.conductance': expected material.property"),
    ({"cameras.tread.file": "missing.csv"}, "cameras.tread.file: no such measurement file"),
    ({"laser.start": "40 s", "laser.stop": "50 s"}, "laser.start 40 s: the laser switches on after the record ends"),
])
def test_a_bad_experiment_is_one_line_naming_file_and_key(tmp_path, change, says):
    e = synthetic(tmp_path, {})
    experiment(tmp_path, **change)
    with pytest.raises(ParameterError) as err:
        fit(Experiment.load(tmp_path / "experiment.yaml"), TIRE)
    assert says in str(err.value) and "experiment.yaml" in str(err.value), str(err.value)
    assert "\n" not in str(err.value)
    assert e is not None


def test_frames_after_the_experiments_end_are_refused(tmp_path):
    synthetic(tmp_path, {})
    experiment(tmp_path, duration="20 s")
    with pytest.raises(ParameterError, match=r"tread.csv: row at t = 20.5 s is after the experiment's end"):
        fit(Experiment.load(tmp_path / "experiment.yaml"), TIRE)


# -- the fit ----------------------------------------------------------------------------------------------------------

def test_a_round_trip_recovers_the_tread_within_its_intervals(tmp_path):
    truth = {TREAD[0]: 1.15, TREAD[1]: 0.9}
    r = fit(synthetic(tmp_path, truth), TIRE)
    assert [p.name for p in r.parameters] == ["tread.conductivity", "tread.heat_capacity"] and not r.held
    for (m, p), f in truth.items():
        name = f"{m}.{p}"
        lo, hi = r.interval(name)
        assert lo < r.base[name] * f < hi, (name, r.values[name], r.base[name] * f, (lo, hi))
        assert r.std()[name] < 0.02
    assert abs(r.noise["tread"] - 0.2) < 0.03  # the noise estimated from the record alone
    assert abs(r.rms["tread"] - 0.2) < 0.03
    assert "tread.conductivity" in r.report()


def test_the_intervals_cover_the_truth_at_their_nominal_rate(tmp_path):
    """50 noise draws of one experiment: the 95 % intervals of each
    parameter must cover the truth about 47.5 times; 43 or fewer has a
    probability under 1 % (binomial), if the intervals are right."""
    truth = {TREAD[0]: 1.15, TREAD[1]: 0.9}
    e = synthetic(tmp_path, truth)
    clean = synthesize(e, TIRE, {"tread": points(TIMES, PIXELS)}, {"tread": 0.0}, truth, write=False)["tread"]
    covered = {"tread.conductivity": 0, "tread.heat_capacity": 0}
    widened = dict(covered)
    rng = np.random.default_rng(7)
    for _ in range(50):
        noisy = type(clean)(clean.file, clean.times, clean.pixels, clean.values + rng.normal(0, 0.3, clean.values.shape))
        r = fit(e.with_measurements({"tread": noisy}), TIRE, suggest=False)
        for name in covered:
            # the data are of this grid: the statistical interval alone is what is checked
            miss = abs(math.log(r.values[name] / (r.base[name] * truth[tuple(name.split("."))])))
            covered[name] += miss < r.z_quantile * r.std()[name]
            lo, hi = r.interval(name)
            widened[name] += lo < r.base[name] * truth[tuple(name.split("."))] < hi
    print("coverage of the 95 % intervals over 50 draws:", covered, "; with the grid's bias:", widened)
    assert all(c >= 44 for c in covered.values()), covered


def test_what_the_experiment_cannot_see_is_held_and_said_so(tmp_path):
    """In 30 s the heat does not reach the liner 10 mm down: its properties
    are not fitted to a confident wrong value but held at the base tire's,
    and the report says which longer experiment would identify what."""
    experiment(tmp_path, **{"fit.parameters": ["tread.conductivity", "tread.heat_capacity", "liner.conductivity",
                                                "liner.heat_capacity"]})
    e = Experiment.load(tmp_path / "experiment.yaml")
    synthesize(e, TIRE, {"tread": points(TIMES, PIXELS)}, {"tread": 0.2}, {("liner", "conductivity"): 1.5})
    r = fit(Experiment.load(tmp_path / "experiment.yaml"), TIRE)
    assert {p.name for p in r.held} == {"liner.conductivity", "liner.heat_capacity"}
    assert "liner.conductivity" not in r.values
    text = r.report()
    assert "not identified, held at the base tire's value: liner.conductivity" in text
    assert [s["change"] for s in r.suggestions] == ["a spot half as wide", "a spot twice as wide",
                                                     "heating and recording three times as long", "twice the laser power"]
    doc = fitted_tire(r, tmp_path / "fitted.yaml")
    assert "liner" not in doc["materials"] and doc["characterization"]["not_identified"] == ["liner.conductivity",
                                                                                            "liner.heat_capacity"]


def test_a_wide_uniform_spot_seen_at_its_centre_gives_the_effusivity_only(tmp_path):
    """The centre of a wide uniform disc heats as a semi-infinite solid
    under a uniform flux, 2 q sqrt(t) / (sqrt(pi) e): the effusivity e =
    sqrt(k rho c) is all it shows. Conductivity and heat capacity come out
    not identified; the report says it determines their effusivity."""
    experiment(tmp_path, **{"laser.profile": "top_hat", "laser.radius": "12 mm", "laser.power": "20 W",
                            "duration": "6 s", "laser.stop": "6 s"})
    e = Experiment.load(tmp_path / "experiment.yaml")
    synthesize(e, TIRE, {"tread": points(np.arange(0.0, 6.0 + 1e-9, 0.25), [[0, 0]])}, {"tread": 0.05}, {})
    r = fit(Experiment.load(tmp_path / "experiment.yaml"), TIRE, suggest=False)
    assert {p.name for p in r.held} == {"tread.conductivity", "tread.heat_capacity"}
    (c,) = r.combinations()
    assert c["effusivity"] < 0.01 < 0.5 < c["diffusivity"], c
    assert "cannot separate tread's conductivity and heat capacity" in r.report()
    assert "it determines their effusivity" in r.report()
    # fitted as the effusivity: the truth (the base tire's) within its interval
    assert [p.name for p in r.parameters] == ["tread.effusivity"]
    lo, hi = r.interval("tread.effusivity")
    assert lo < r.base["tread.effusivity"] < hi and hi / lo < 1.05  # +-1.6 %: the grid's bias on this coarse test
    assert "not separated: tread.conductivity, fitted through tread.effusivity" in r.report()
    doc = fitted_tire(r, tmp_path / "fitted.yaml")
    (tmp_path / "fitted.yaml").write_text(yaml.safe_dump(doc))
    fitted = Tire.load(tmp_path / "fitted.yaml")
    k_ratio = fitted.spec.materials["tread"].conductivity.points[0][1] / TIRE.spec.materials["tread"].conductivity.points[0][1]
    c_ratio = (fitted.spec.materials["tread"].specific_heat.points[0][1]
               / TIRE.spec.materials["tread"].specific_heat.points[0][1])
    assert math.isclose(k_ratio, c_ratio, rel_tol=1e-12)  # scaled alike: the diffusivity kept


def test_multi_start_finds_the_same_minimum(tmp_path):
    r = fit(synthetic(tmp_path, {TREAD[0]: 1.15, TREAD[1]: 0.9}), TIRE, starts=4, suggest=False)
    assert len(r.starts) == 4 and not any(s["distinct"] for s in r.starts)


# -- the fitted tire --------------------------------------------------------------------------------------------------

def test_the_fitted_tire_inherits_the_base_and_carries_the_fit(tmp_path):
    truth = {TREAD[0]: 1.15, TREAD[1]: 0.9}
    r = fit(synthetic(tmp_path, truth), TIRE, suggest=False)
    path = write_fitted_tire(r, tmp_path / "fitted.yaml")
    raw = yaml.safe_load(path.read_text())
    assert raw["base"] == "rear_180_55_ZR17"
    fitted = Tire.load(path)
    t0 = 298.15
    for prop, table, unit in (("conductivity", "conductivity", "W/(m*K)"), ("heat_capacity", "specific_heat", "J/(kg*K)")):
        from tirelab.characterization.experiment import at_temperature

        got = at_temperature(getattr(fitted.spec.materials["tread"], table), unit, t0)
        if prop == "heat_capacity":
            got *= fitted.spec.materials["tread"].density
        assert math.isclose(got, r.values[f"tread.{prop}"], rel_tol=1e-9)
    assert fitted.spec.layers == TIRE.spec.layers and fitted.spec.materials["belt"] == TIRE.spec.materials["belt"]
    assert "laser characterization 'small'" in fitted.spec.materials["tread"].source
    c = fitted.spec.characterization
    assert c.parameters == ["tread.conductivity", "tread.heat_capacity"]
    b = np.array([r.grid_bias[p.name] for p in r.parameters])
    assert np.allclose(c.log_covariance, r.covariance + np.outer(b, b))  # the intervals' whole uncertainty
    # drawn tires spread as the covariance says
    drawn = sampled_tires(fitted, 400, seed=1)
    k = np.log([at_temperature(d.spec.materials["tread"].conductivity, "W/(m*K)", t0) for d in drawn])
    assert abs(np.std(k) / math.sqrt(c.log_covariance[0][0]) - 1) < 0.15


def test_characterize_on_the_command_line(tmp_path):
    synthetic(tmp_path, {TREAD[0]: 1.15, TREAD[1]: 0.9})
    out = tmp_path / "fitted.yaml"
    run = subprocess.run([sys.executable, "-m", "tirelab.cli", "characterize", str(tmp_path / "experiment.yaml"),
                          "--tire", "rear_180_55_ZR17", "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "tread.conductivity" in run.stdout and out.is_file() and out.with_suffix(".png").is_file()
    experiment(tmp_path, **{"laser.power": "0 W"})
    run = subprocess.run([sys.executable, "-m", "tirelab.cli", "characterize", str(tmp_path / "experiment.yaml"),
                          "--tire", "rear_180_55_ZR17", "--out", str(tmp_path / "again.yaml")],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "laser.power" in run.stderr
    assert "Traceback" not in run.stderr and not (tmp_path / "again.yaml").exists()
    run = subprocess.run([sys.executable, "-m", "tirelab.cli", "characterize", str(tmp_path / "experiment.yaml"),
                          "--tire", "rear_180_55_ZR17", "--out", str(tmp_path / "again.yaml"), "--figure",
                          str(tmp_path / "fig.txt")], capture_output=True, text=True)
    assert run.returncode == 2 and "--figure" in run.stderr and not (tmp_path / "again.yaml").exists()


def test_the_fits_uncertainty_is_carried_to_a_thermal_run(tmp_path):
    """A tire characterized with a loose tread (an interval inflated 20 times
    by hand): the drawn tires' peak tread temperatures spread, the nominal
    within the spread, a wider covariance a wider spread."""
    from tirelab.characterization.output import propagate

    from helpers import constant_telemetry

    r = fit(synthetic(tmp_path, {TREAD[0]: 1.15, TREAD[1]: 0.9}), TIRE, suggest=False)
    doc = fitted_tire(r, tmp_path / "fitted.yaml")
    run = constant_telemetry(20.0, Fz=1500.0, vx=30.0, slip_ratio=0.03, slip_angle=0.05)
    spreads = []
    for inflate in (20.0, 40.0):
        doc["characterization"]["log_covariance"] = (np.asarray(r.covariance) * inflate**2).tolist()
        path = tmp_path / f"loose_{inflate:g}.yaml"
        path.write_text(yaml.safe_dump(doc))
        s = propagate(Tire.load(path), run, samples=8, seed=3)
        peak = s["T_tread_surface peak[degC]"]
        assert peak["q05"] <= peak["nominal"] <= peak["q95"] and peak["std"] > 0
        spreads.append(peak["std"])
    assert 1.4 < spreads[1] / spreads[0] < 2.8, spreads
