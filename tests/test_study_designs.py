"""Study designs beyond the factorial: Sobol indices through the whole
study path against a function whose indices are known, an optimization
asked of Optuna batch by batch, and the same table from a Dask cluster."""

import math
import textwrap

import numpy as np
import pandas as pd
import pytest

from tirelab.errors import ParameterError
from tirelab.study import Study
from tirelab.study.runner import metric_names

#: The Ishigami function's inputs, each uniform on [-pi, pi], reached through
#: three factors of the study path whose ranges map onto it affinely (Sobol
#: indices do not change under an affine map of an input).
ISHIGAMI = {"weather.T_air": (280.0, 300.0), "weather.T_track": (290.0, 330.0), "weather.road_grip": (0.5, 1.5)}
A, B = 7.0, 0.1


def ishigami_ride(where, case):
    """A stand-in for a ride: the Ishigami function of the case's resolved
    weather (Ishigami and Homma 1990)."""
    from tirelab.units import si

    w = case.resolved["weather"]
    given = {"weather.T_air": si(w["T_air"], "K", "T_air"), "weather.T_track": si(w["T_track"], "K", "T_track"),
             "weather.road_grip": float(w["road_grip"])}
    x1, x2, x3 = (-math.pi + 2 * math.pi * (given[k] - lo) / (hi - lo) for k, (lo, hi) in ISHIGAMI.items())
    y = math.sin(x1) + A * math.sin(x2) ** 2 + B * x3 ** 4 * math.sin(x1)
    return {"y[-]": y, "crashed": False}, pd.DataFrame({"y": [y]}, index=pd.Index([0.0], name="t"))


def ishigami_indices():
    """The Ishigami function's Sobol indices in closed form (Sobol' and
    Levitan 1999; Saltelli et al., Global Sensitivity Analysis, 2008)."""
    v1 = 0.5 * (1 + B * math.pi ** 4 / 5) ** 2
    v2 = A ** 2 / 8
    v13 = B ** 2 * math.pi ** 8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return {"S1": [v1 / v, v2 / v, 0.0], "ST": [(v1 + v13) / v, v2 / v, v13 / v]}


def test_the_closed_form_ishigami_indices_are_the_published_ones():
    """The reference itself, against the values printed in the literature
    (S1 0.3139, 0.4424, 0; ST 0.5576, 0.4424, 0.2437)."""
    ref = ishigami_indices()
    assert ref["S1"] == pytest.approx([0.3139, 0.4424, 0.0], abs=1e-4)
    assert ref["ST"] == pytest.approx([0.5576, 0.4424, 0.2437], abs=1e-4)


def test_sobol_indices_through_the_study_path_are_the_ishigami_functions(tmp_path):
    """A Sobol design (Saltelli's sampling, 512 base points: 2560 cases)
    over three factors of the study file, each case resolved, keyed,
    ridden in the process pool, stored and read back in the design's
    order, its indices from the table: each within twice its 95 %
    bootstrap half-width (about four standard errors) and 0.08 of the
    closed form (measured: 0.002 to 0.05); the rerun rides nothing."""
    ranges = "\n".join(f"  {k}: [{lo} {'K' if 'T_' in k else ''}, {hi} {'K' if 'T_' in k else ''}]".replace(" ]", "]").replace(" ,", ",")
                       for k, (lo, hi) in ISHIGAMI.items())
    text = f"name: ishigami\nbase: {{maneuver: {{kind: straight, length: 30 m}}}}\nfactors:\n{ranges}\n" \
           f"design: {{sobol: {{samples: 512, seed: 3}}}}\n"
    path = tmp_path / "s.yaml"
    path.write_text(text)
    study = Study.load(path)
    assert len(study.cases) == 512 * (3 + 2)
    table = study.run(tmp_path / "out", workers=2, ride=ishigami_ride)
    assert table.attrs["ridden"] == len(study.cases)
    si = study.sobol_indices(table, "y[-]")
    ref = ishigami_indices()
    for name in ("S1", "ST"):
        err = np.abs(si[name].to_numpy() - ref[name])
        print(name, "tirelab", np.round(si[name].to_numpy(), 4), "exact", np.round(ref[name], 4),
              "conf", np.round(si[f"{name}_conf"].to_numpy(), 4))
        assert (err <= 2 * si[f"{name}_conf"].to_numpy()).all() and (err < 0.08).all(), (name, err)
    assert list(si.index) == list(ISHIGAMI)
    assert study.run(tmp_path / "out", workers=2, ride=ishigami_ride).attrs["ridden"] == 0


@pytest.mark.parametrize("design, message", [
    ("{sobol: {samples: 100}}", "a power of 2"),
    ("{sobol: {samples: 64, order: 2}}", "key 'design.sobol.order': unknown"),
    ("{optimize: {trials: 4, objectives: {'rear.window.time_inn[s]': maximize}}}", "'rear.window.time_inn[s]' is no metric"),
    ("{optimize: {trials: 4}}", "key 'design.optimize.objectives': required"),
    ("{optimize: {trials: 4, objectives: {'rear.window.time_in[s]': most}}}", "maximize or minimize"),
    ("{optimize: {trials: 4, objectives: {'mean_speed[m/s]': maximize}, constraints: ['rear.T_tread_core.peak[degC] < 90']}}",
     "constraints[0]"),
    ("{optimize: {trials: 4, objectives: {crashed: minimize}}}", "not a number to optimize"),
    ("{latin_hypercube: {samples: 4, seed: abc}}", "key 'design.latin_hypercube.seed'"),
    ("{anneal: {steps: 3}}", "key 'design'"),
])
def test_bad_designs_are_one_line_errors_naming_file_and_key(tmp_path, design, message):
    path = tmp_path / "s.yaml"
    path.write_text(f"name: x\nfactors:\n  weather.T_air: [20 degC, 30 degC]\ndesign: {design}\n")
    with pytest.raises(ParameterError) as e:
        Study.load(path)
    assert message in str(e.value) and str(path) in str(e.value) and "\n" not in str(e.value), str(e.value)


def test_an_optimization_checks_its_space_before_any_run(tmp_path):
    """An optimization has no cases before it runs; the ends of its ranges
    and its choices are built at load, so a bad value is an error then."""
    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent("""\
        name: x
        factors:
          tires.rear.inflation.pressure: [1.6 bar, 2.2 kg]
        design: {optimize: {trials: 4, objectives: {"rear.window.time_in[s]": maximize}}}
        """))
    with pytest.raises(ParameterError, match="2.2 kg"):
        Study.load(path)


def quadratic_ride(where, case):
    """A stand-in ride with a known optimum: two objectives of the tire
    pressure p (bar) and the track temperature T (degC), f1 = (p - 1.8)^2 +
    ((T - 30) / 10)^2 and f2 = (p - 2.0)^2 + ((T - 40) / 10)^2, whose Pareto
    set is the segment from (1.8, 30) to (2.0, 40)."""
    from tirelab.units import si

    p = si(case.resolved["tires"]["rear"]["inflation.pressure"], "Pa", "p") / 1e5
    t = si(case.resolved["weather"]["T_track"], "K", "T") - 273.15
    f1, f2 = (p - 1.8) ** 2 + ((t - 30) / 10) ** 2, (p - 2.0) ** 2 + ((t - 40) / 10) ** 2
    return {"f1[-]": f1, "f2[-]": f2, "p[bar]": p, "crashed": False}, pd.DataFrame({"f1": [f1]}, index=pd.Index([0.0], name="t"))


def test_an_optimization_finds_the_pareto_front_and_resumes(tmp_path, monkeypatch):
    """TPE (Optuna's default sampler here), 96 trials in batches of 8, on
    two objectives with a known Pareto set and a constraint p <= 1.95 bar:
    the front's points all meet the constraint and lie near the set (their
    distance from the segment, in the scaled variables, at most 0.15,
    median 0.05; measured 0.113 and 0.028), its ends near the objectives'
    least values; a rerun asks the same trials and rides none; the trials
    do not depend on how many processes ride them."""
    import tirelab.study.runner as runner

    monkeypatch.setattr(runner, "metric_names", lambda laps=False: ["f1[-]", "f2[-]", "p[bar]"])
    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent("""\
        name: pareto
        base: {maneuver: {kind: straight, length: 30 m}}
        factors:
          tires.rear.inflation.pressure: [1.5 bar, 2.3 bar]
          weather.T_track: [20 degC, 50 degC]
        design:
          optimize:
            trials: 96
            seed: 2
            batch: 8
            objectives:
              f1[-]: minimize
              f2[-]: minimize
            constraints: ["p[bar] <= 1.95"]
        """))
    study = Study.load(path)
    table = study.run(tmp_path / "out", workers=2, ride=quadratic_ride)
    assert len(table) == 96 and list(table["trial"]) == list(range(96))
    front = table[table["pareto"]]
    assert len(front) >= 3 and (front["p[bar]"] <= 1.95).all() and front["feasible"].all()
    p, t = front["p[bar]"].to_numpy(), front["weather.T_track[SI]"].to_numpy() - 273.15
    # distance from the segment (1.8, 3.0) - (2.0, 4.0) in (p, T / 10)
    a, b = np.array([1.8, 3.0]), np.array([2.0, 4.0])
    pts = np.column_stack([p, t / 10])
    u = np.clip(((pts - a) @ (b - a)) / ((b - a) @ (b - a)), 0, 1)
    dist = np.linalg.norm(pts - (a + u[:, None] * (b - a)), axis=1)
    print("pareto points", len(front), "distance from the Pareto set: median", round(float(np.median(dist)), 4),
          "largest", round(float(dist.max()), 4), "least f1, f2", front["f1[-]"].min(), front["f2[-]"].min())
    assert dist.max() < 0.15 and np.median(dist) < 0.05
    assert front["f1[-]"].min() < 0.01 and front["f2[-]"].min() < 0.0025 + 0.03  # the ends: (1.8, 30), (1.95, 40)
    again = study.run(tmp_path / "out", workers=1, ride=quadratic_ride)
    assert again.attrs["ridden"] == 0 and list(again["key"]) == list(table["key"])


def test_the_metric_names_are_the_columns_a_ride_gives():
    """`metric_names` (what objectives may name) against the metrics of a
    real ride, a lap's included."""
    import tirelab
    from tirelab.study import metrics
    from tirelab.vehicle import Bike
    from tirelab.vehicle import maneuvers as mv

    r = tirelab.ride(Bike.load("pre_moto3"), mv.straight(length="20 m", speed="10 m/s"))
    assert list(metrics(r)) == metric_names()
    assert set(metrics(r, laps=1)) == set(metric_names(laps=True))


def test_a_dask_cluster_gives_the_pools_table(tmp_path):
    """The same study ridden by the process pool and by a 2-worker Dask
    LocalCluster on loopback: identical tables (every metric equal, not
    close) and identical channels."""
    from tirelab.study import Store

    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent("""\
        name: dask
        base: {maneuver: {kind: straight, length: 30 m, speed: 12 m/s}}
        factors:
          weather.T_track: [25 degC, 45 degC]
        """))
    study = Study.load(path)
    pool = study.run(tmp_path / "pool", workers=2)
    dask = study.run(tmp_path / "dask", workers=2, dask="local")
    assert dask.attrs["ridden"] == 2
    pd.testing.assert_frame_equal(pool, dask, check_exact=True)
    for key in pool["key"]:
        pd.testing.assert_frame_equal(Store(tmp_path / "pool").channels(key), Store(tmp_path / "dask").channels(key),
                                      check_exact=True)
    with pytest.raises(ParameterError, match="--dask 'udp:1'"):
        study.run(tmp_path / "x", dask="udp:1")
    with pytest.raises(ParameterError, match="--dask tcp://127.0.0.1:9: cannot reach the scheduler"):
        study.run(tmp_path / "x", dask="tcp://127.0.0.1:9")


def choice_ride(where, case):
    """A stand-in ride over three pressures; its `w[s]` has no value above
    2 bar (as a warm-up time the window never reached)."""
    from tirelab.units import si

    p = si(case.resolved["tires"]["rear"]["inflation.pressure"], "Pa", "p") / 1e5
    return ({"f1[-]": (p - 1.9) ** 2, "w[s]": None if p > 2.0 else 10 * p, "crashed": False},
            pd.DataFrame({"f1": [p]}, index=pd.Index([0.0], name="t")))


def test_repeated_trials_and_constraints_without_a_value(tmp_path, monkeypatch):
    """Three choices, ten trials: the sampler asks cases again (each ridden
    once); a constraint whose metric has no value makes the trial
    infeasible, not the study fail; the report is written. A Sobol design
    of one factor, whose Saltelli matrices repeat points, loads."""
    import tirelab.study.runner as runner
    from tirelab.report import write_report

    monkeypatch.setattr(runner, "metric_names", lambda laps=False: ["f1[-]", "w[s]"])
    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent("""\
        name: choices
        base: {maneuver: {kind: straight, length: 30 m}}
        factors:
          tires.rear.inflation.pressure: [1.7 bar, 1.9 bar, 2.1 bar]
        design:
          optimize:
            trials: 10
            seed: 1
            objectives: {"f1[-]": minimize}
            constraints: ["w[s] <= 30"]
        """))
    table = Study.load(path).run(tmp_path / "out", workers=1, ride=choice_ride)
    assert len(table) == 10 and table["key"].nunique() <= 3 and table.attrs["ridden"] == table["key"].nunique()
    high = table["tires.rear.inflation.pressure"] == "2.1 bar"
    assert not table[high]["feasible"].any() and table[~high]["feasible"].all()
    assert list(table[table["pareto"]]["tires.rear.inflation.pressure"].unique()) == ["1.9 bar"]
    assert write_report(tmp_path / "out").is_file()
    one = tmp_path / "one.yaml"
    one.write_text("name: one\nfactors: {weather.T_air: [280 K, 300 K]}\ndesign: {sobol: {samples: 4}}\n")
    assert len(Study.load(one).cases) == 4 * 3
