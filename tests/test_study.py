"""Setup studies: a study file expanded into cases, each ridden into a
store that survives a kill; a study's numbers are the individual rides'
bit for bit; bad input is a one-line error before any run starts."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import tirelab
from tirelab.errors import ParameterError
from tirelab.study import Store, Study, metrics
from tirelab.vehicle import Bike
from tirelab.vehicle import maneuvers as mv

STUDY = """\
name: tiny
base:
  bike: pre_moto3
  maneuver: {kind: straight, length: 30 m, speed: 12 m/s}
factors:
  tires.rear.inflation.pressure: [1.7 bar, 2.1 bar]
  weather.T_track: [25 degC, 45 degC]
"""


def write(tmp_path, text=STUDY, name="study.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_a_study_is_the_individual_rides_bit_for_bit(tmp_path):
    """2 x 2 factorial: four cases, stored in the design's order, each the
    ride `tirelab.ride` gives with the same bike, tire and weather by hand
    (every channel equal, not close); the factor values are columns, as
    given and in SI."""
    study = Study.load(write(tmp_path))
    assert len(study.cases) == 4 and len({c.key for c in study.cases}) == 4
    table = study.run(tmp_path / "out", workers=2)
    assert list(table["key"]) == [c.key for c in study.cases]
    assert list(table["tires.rear.inflation.pressure"]) == ["1.7 bar", "1.7 bar", "2.1 bar", "2.1 bar"]
    assert table["weather.T_track[SI]"].tolist() == pytest.approx([298.15, 318.15] * 2)
    store = Store(tmp_path / "out")
    for case, (_, row) in zip(study.cases, table.iterrows()):
        bike = Bike.load("pre_moto3")
        bike.tires["rear"] = bike.tires["rear"].override({"inflation.pressure": case.values["tires.rear.inflation.pressure"]})
        r = tirelab.ride(bike, mv.straight(length="30 m", speed="12 m/s"), t_track=case.values["weather.T_track"])
        stored = store.channels(case.key)
        for end in ("front", "rear"):
            ch = getattr(r, end).channels
            for name in ch.columns:
                assert np.array_equal(stored[f"{end}.{name}"].to_numpy(), ch[name].to_numpy(), equal_nan=True), (end, name)
        for name in r.vehicle.columns.drop("t", errors="ignore"):
            assert np.array_equal(stored[name].to_numpy(), r.vehicle[name].to_numpy()), name
        for name, value in metrics(r).items():
            assert row[name] == value or (value != value and row[name] != row[name]), name
    # The lower pressure's larger patch runs the rear warmer; the warmer track too.
    t = table.set_index(["tires.rear.inflation.pressure", "weather.T_track"])["rear.T_tread_core.final[degC]"]
    assert t["1.7 bar", "25 degC"] > t["2.1 bar", "25 degC"] and t["1.7 bar", "45 degC"] > t["1.7 bar", "25 degC"]


def test_a_rerun_rides_only_what_is_missing(tmp_path):
    """Run, lose one run's record, run again: one ride (counted), the
    others cache hits; an unchanged study rides nothing."""
    path = write(tmp_path)
    study = Study.load(path)
    study.run(tmp_path / "out", workers=1)
    store = Store(tmp_path / "out")
    store.channels_path(study.cases[2].key).unlink()
    calls = []
    table = study.run(tmp_path / "out", workers=1, progress=lambda done, total: calls.append(done))
    assert calls == [3, 4] and len(table) == 4
    calls.clear()
    Study.load(path).run(tmp_path / "out", workers=1, progress=lambda done, total: calls.append(done))
    assert calls == [4]


def _started_until_a_run_is_stored(cmd, out, text):
    """The study command started in its own process group, once it has
    stored a run (or ended, or 300 s passed)."""
    p = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=text)
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None:
        if any(out.glob("runs/*.parquet")) and len(Store(out).done()) >= 1:
            break
        time.sleep(0.05)
    return p


def test_a_killed_study_resumes_with_what_is_missing(tmp_path):
    """SIGKILL the CLI once a run is stored; the rerun rides only the cases
    the store does not hold whole (counted from its report)."""
    path = write(tmp_path)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tirelab.cli", "study", "run", str(path), "--out", str(out), "--workers", "1"]
    study = Study.load(path)
    p = _started_until_a_run_is_stored(cmd, out, text=False)
    os.killpg(p.pid, signal.SIGKILL)
    _, err = p.communicate()
    before = {k: Store(out).channels_path(k).stat().st_mtime_ns for k in Store(out).done()}
    assert 1 <= len(before) < 4, err
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert f"{4 - len(before)} ridden now, {len(before)} already stored" in r.stdout
    assert Store(out).done() == {c.key for c in study.cases}
    # What was stored before the kill was not ridden again.
    assert all(Store(out).channels_path(k).stat().st_mtime_ns == t for k, t in before.items())


def test_ctrl_c_stops_a_study_and_the_rerun_resumes(tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) once a
    run is stored: one line, exit status 130; the rerun rides only what
    was missing."""
    path = write(tmp_path)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tirelab.cli", "study", "run", str(path), "--out", str(out), "--workers", "1"]
    p = _started_until_a_run_is_stored(cmd, out, text=True)
    os.killpg(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=120)
    stored = len(Store(out).done())
    assert p.returncode == 130 and err.strip() == "tirelab: interrupted", (p.returncode, err)
    assert 1 <= stored < 4
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0 and f"{4 - stored} ridden now, {stored} already stored" in r.stdout, r.stdout + r.stderr


def test_the_key_is_what_the_case_rides(tmp_path, monkeypatch):
    """The key changes when the bike file changes on disk, even under the
    same name and factor values; whole bikes are factors; the same study
    from another folder keys the same (paths are the study file's)."""
    bike = tmp_path / "mine.yaml"
    bike.write_text("base: pre_moto3\nname: mine\n")
    text = """\
        name: keys
        base: {bike: mine.yaml, maneuver: {kind: straight, length: 30 m}}
        factors: {weather.T_air: [20 degC]}
        """
    first = Study.load(write(tmp_path, text)).cases[0].key
    monkeypatch.chdir(tmp_path.parent)
    assert Study.load(tmp_path / "study.yaml").cases[0].key == first
    bike.write_text("base: pre_moto3\nname: mine\nrider: {mass: 70 kg}\n")
    assert Study.load(tmp_path / "study.yaml").cases[0].key != first
    both = Study.load(write(tmp_path, """\
        name: bikes
        factors: {bike: [pre_moto3, pre_moto3_swingarm_526]}
        """, "bikes.yaml"))
    assert len({c.key for c in both.cases}) == 2


def test_a_run_that_fails_is_a_row_with_its_error(tmp_path):
    """A worker's exception becomes the row's error (the study goes on);
    it is not stored, so a rerun tries it again."""
    from tirelab.study.runner import _worker, ride_case
    from tirelab.study.spec import Case

    study = Study.load(write(tmp_path))
    case = study.cases[0]
    broken = Case(values=case.values, resolved={**case.resolved, "start": {"kind": "frozen"}}, key=case.key)
    key, row, ch, error = _worker(ride_case, study.where, broken)
    assert key == case.key and row is None and "start.kind = 'frozen'" in error and "\n" not in error


def test_a_crash_is_a_row(tmp_path):
    """A rider who crashes is a result: the row is flagged, the study goes on."""
    study = Study.load(write(tmp_path, """\
        name: slippery
        base:
          maneuver: {kind: steady_turn, radius: 30 m, speed: 14 m/s, duration: 6 s}
        factors:
          weather.road_grip: [1.0, 0.3]
        """))
    table = study.run(tmp_path / "out", workers=1)
    assert list(table["crashed"]) == [False, True]
    assert "saturated" in table["crash"].iloc[1]


@pytest.mark.parametrize("text, message", [
    ("name: x\nfactors: {bikes.mass: [1]}\n", "key 'factors.bikes.mass': a factor path is one of"),
    ("name: x\nfactors: {weather.road_grip: [high]}\n", "weather.road_grip = 'high'"),
    ("name: x\nfactors: {rider.nerve: [1]}\n", "rider.nerve: unknown gain"),
    ("name: x\nfactors: {maneuver.kind: [speed_profile]}\n", "maneuver.kind = 'speed_profile'"),
    ("name: x\nfactors: {bike: [meijaard_benchmark]}\n", "a benchmark bike"),
    ("name: x\nfactors: {weather.T_air: [20 degC, 20 degC]}\n", "ride the same"),
    ("name: x\nfactors: {weather.T_air: [20 degC]}\ndesign: {cases: [{weather.T_air: 30 degC}]}\n", "leave 'factors' out"),
    ("name: x\nfactors: {weather.rain: [1]}\n", "key 'factors.weather.rain': unknown weather key 'rain'"),
    ("name: x\nfactors: {tires.rear.inflation.pressure: []}\n", "key 'factors.tires.rear.inflation.pressure': a non-empty list"),
    ("name: x\nfactors: {tires.rear.inflation.pressure: [2 kg]}\n", "case tires.rear.inflation.pressure = 2 kg"),
    ("name: x\nfactors: {tires.rear.inflation.presure: [2 bar]}\n", "inflation.presure"),
    ("name: x\nfactors: {maneuver.cones: [3]}\nbase: {maneuver: {kind: lap}}\n", "maneuver lap"),
    ("name: x\nbase: {maneuver: {kind: wheelie}}\n", "key 'base.maneuver.kind': 'wheelie'"),
    ("name: x\ndesign: {cases: []}\n", "key 'design.cases': a non-empty list"),
    ("factors: {}\n", "key 'name'"),
])
def test_bad_studies_are_one_line_errors_naming_file_and_key(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(ParameterError) as e:
        Study.load(path)
    assert message in str(e.value) and str(path) in str(e.value) and "\n" not in str(e.value), str(e.value)


def test_a_bad_study_stops_the_cli_before_any_run(tmp_path):
    """Exit status 2, one line on stderr, no traceback, nothing written."""
    path = write(tmp_path, "name: x\nfactors: {tires.rear.inflation.pressure: [1.9 bar, 2 kg]}\n")
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", "study", "run", str(path), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "2 kg" in r.stderr and not (tmp_path / "o").exists()


def test_a_latin_hypercube_puts_one_sample_in_each_stratum(tmp_path):
    """8 samples of two ranges: each range cut into 8 equal strata holds
    one sample each (the Latin hypercube's defining property), all within
    the range, in the range's unit; the same seed gives the same cases."""
    text = """\
        name: lhs
        base: {maneuver: {kind: straight, length: 30 m}}
        factors:
          tires.rear.inflation.pressure: [1.6 bar, 2.2 bar]
          weather.road_grip: [0.8, 1.2]
        design: {latin_hypercube: {samples: 8, seed: 7}}
        """
    study = Study.load(write(tmp_path, text))
    assert len(study.cases) == 8
    p = np.array([float(c.values["tires.rear.inflation.pressure"].removesuffix(" bar")) for c in study.cases])
    g = np.array([c.values["weather.road_grip"] for c in study.cases])
    for x, lo, hi in ((p, 1.6, 2.2), (g, 0.8, 1.2)):
        assert ((x >= lo) & (x <= hi)).all()
        assert sorted(np.floor((x - lo) / (hi - lo) * 8).astype(int)) == list(range(8))
    assert [c.key for c in Study.load(tmp_path / "study.yaml").cases] == [c.key for c in study.cases]
    with pytest.raises(ParameterError, match="a Latin hypercube takes a range"):
        Study.load(write(tmp_path, text.replace("[0.8, 1.2]", "[0.8, 1.0, 1.2]")))


def test_the_papers_three_tests_ship_as_studies(tmp_path):
    """Test I (path A against B), II (swingarm 506 against 526 mm) and III
    (fork angle 19.8 against 24.8 deg) as the paper pairs them; Test I
    ridden here on a short slalom (3 cones): the tight line brakes and
    drives more than the wide one (the paper's Table 4 finding)."""
    shipped = {name: Study.load(name) for name in Study.names()}  # every shipped study loads
    assert "warmers_and_pressure_race_lap" in shipped  # the demo's
    pairs = {name: [c.values for c in s.cases] for name, s in shipped.items() if name.startswith("paper_")}
    assert pairs == {"paper_test_1_lines": [{"maneuver.line": "tight"}, {"maneuver.line": "wide"}],
                     "paper_test_2_swingarm": [{"bike": "pre_moto3"}, {"bike": "pre_moto3_swingarm_526"}],
                     "paper_test_3_fork": [{"bike": "pre_moto3"}, {"bike": "pre_moto3_fork_24.8"}]}
    raw = Study.load("paper_test_1_lines").raw
    raw["base"]["maneuver"]["cones"] = 3
    table = Study.from_dict(raw, where=str(tmp_path / "t1.yaml")).run(tmp_path / "out", workers=2)
    fx = table.set_index("maneuver.line")["rear.mean_abs_Fx[N]"]
    assert fx["tight"] > fx["wide"]
    with pytest.raises(ParameterError, match="no such study file .*paper_test_1_lines"):
        Study.load("paper_test_9")


def test_the_setups_names_are_the_bike_files_keys(tmp_path):
    """`bike.fork.angle` and `bike.swingarm.length` (the issue's names)
    ride what `bike.geometry.caster_angle` and `...swingarm_length` do:
    the same keys; the columns keep the names given."""
    text = "name: a\nfactors:\n  bike.fork.angle: [22 deg]\n  bike.swingarm.length: [520 mm]\n"
    study = Study.load(write(tmp_path, text, "a.yaml"))
    same = Study.load(write(tmp_path, text.replace("bike.fork.angle", "bike.geometry.caster_angle")
                            .replace("bike.swingarm.length", "bike.geometry.swingarm_length"), "b.yaml"))
    assert study.cases[0].key == same.cases[0].key
    assert list(study.cases[0].values) == ["bike.fork.angle", "bike.swingarm.length"]
