"""The FMU of the coupled tire: FMPy validates its model description and
simulates it; driven step by step on the generator's slalom kinematics it
gives what `simulate_tire` gives, to 1e-9."""

import subprocess
import sys
import zipfile

import numpy as np
import pytest

import tirelab
from tirelab import _core, fmu
from tirelab.coupled import simulate_tire

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi3 import FMU3Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402


@pytest.fixture(scope="module")
def rear_fmu(tmp_path_factory):
    return fmu.export("rear_180_55_ZR17", tmp_path_factory.mktemp("fmu") / "rear.fmu")


def test_the_fmu_is_valid_fmi3_and_self_contained(rear_fmu):
    assert validate_fmu(str(rear_fmu)) == []
    md = read_model_description(str(rear_fmu))
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == "tirelab_tire"
    names = {v.name: v for v in md.modelVariables}
    assert [v.name for v in md.modelVariables if v.causality == "input"] == list(_core.WHEEL_INPUTS)
    assert {"Fx", "Fy", "Mz", "omega", "T_tread_core", "T_inner_air", "p_gauge", "grip"} <= set(names)
    assert names["Fy"].unit == "N" and names["T_tread_core"].unit == "K" and names["slip_angle"].unit == "rad"
    assert names["inflation_pressure"].start == "190000.0" and names["road_grip"].variability == "tunable"
    with zipfile.ZipFile(rear_fmu) as z:
        assert sorted(z.namelist()) == ["binaries/x86_64-linux/tirelab_tire.so", "modelDescription.xml",
                                        "resources/coupled.json", "resources/thermal.json"]
        lib = z.read("binaries/x86_64-linux/tirelab_tire.so")
    assert b"libpython" not in lib and b"Py_Initialize" not in lib  # no Python inside


def test_fmpy_simulates_it_and_a_parameter_reaches_the_tire(rear_fmu):
    t = np.arange(0, 3.0001, 0.01)
    sig = np.zeros(len(t), dtype=[("time", "f8"), ("Fz", "f8"), ("vx", "f8"), ("slip_angle", "f8"), ("camber", "f8")])
    sig["time"], sig["Fz"], sig["vx"], sig["slip_angle"], sig["camber"] = t, 1200.0, 30.0, 0.02, 0.5
    runs = {p: fmpy.simulate_fmu(str(rear_fmu), stop_time=3.0, output_interval=1e-3, input=sig,
                                 start_values={"inflation_pressure": p}, output=["Fy", "p_gauge", "T_tread_surface"])
            for p in (1.7e5, 2.1e5)}
    for p, r in runs.items():
        assert r["p_gauge"][0] == pytest.approx(p, rel=1e-12)  # set at the set temperature, read at the start
        assert r["Fy"][-1] < -500 and r["T_tread_surface"][-1] > r["T_tread_surface"][0]
    assert runs[1.7e5]["Fy"][-1] != runs[2.1e5]["Fy"][-1]


def test_stepped_on_the_slalom_it_matches_simulate_tire_to_1e_9(rear_fmu):
    """The generator's 20 s slalom (rear tire): simulate_tire steps the
    component at 1 ms at the inputs' mean over each step (their midpoint
    value: the samples are 10 ms apart). The FMU gets the same values at the
    same 1 ms communication steps; a thermal step's mechanics are the time
    mean of its 100 steps' outputs, its state (grip, pressure, temperatures)
    the last step's. The patch is left out: a step's output carries the
    patch at that step's load, a whole-series record the thermal step's, at
    its mean load, a different quantity by design."""
    tire = tirelab.Tire.load("rear_180_55_ZR17")
    tel = tirelab.maneuvers.slalom(duration=20)["rear"]
    ref = simulate_tire(tire, tel, mechanics="mf", coupled=True).forces
    md = read_model_description(str(rear_fmu))
    f = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(rear_fmu)), modelIdentifier="tirelab_tire", instanceName="rear")
    f.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    air = float(tel.data["T_air"].iloc[0])  # simulate_tire starts the tire at the air's temperature
    f.setFloat64([vr["initial_temperature"], vr["initial_air_temperature"]], [air, air])
    f.enterInitializationMode()
    f.exitInitializationMode()
    inputs = list(_core.WHEEL_INPUTS)
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and not v.name.startswith("patch_")]
    ivr, ovr = [vr[n] for n in inputs], [vr[n] for n in outputs]
    state = np.arange(len(outputs)) >= outputs.index("grip")  # TIRE_OUTPUTS: the mechanics, then the state
    t, cols = tel.data["t"].to_numpy(), {c: tel.data[c].to_numpy() for c in inputs}
    rows, h = [np.array(f.getFloat64(ovr, len(ovr)))], 1e-3
    for k in range(int(round(t[-1] / 0.1))):
        mean = np.zeros(len(ovr))
        for j in range(100):
            a = k * 0.1 + j * h
            b = (k + 1) * 0.1 if j == 99 else a + h
            f.setFloat64(ivr, [float(np.interp(0.5 * (a + b), t, cols[c])) for c in inputs])
            f.doStep(a, b - a)
            mean += (b - a) / 0.1 * np.array(f.getFloat64(ovr, len(ovr)))
        rows.append(np.where(state, np.array(f.getFloat64(ovr, len(ovr))), mean))
    f.terminate()
    f.freeInstance()
    got = np.array(rows)
    assert len(got) == len(ref)
    for i, name in enumerate(outputs):
        want = ref[name].to_numpy()
        scale = np.max(np.abs(want))
        assert np.max(np.abs(got[:, i] - want)) <= 1e-9 * scale, name
    assert np.ptp(ref["T_tread_surface"]) > 2 and np.max(np.abs(ref["Fy"])) > 500  # it did something


def test_export_from_the_command_line_and_its_errors(tmp_path):
    out = tmp_path / "front.fmu"
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", "fmu", "export", str(out), "--tire", "front_120_70_ZR17",
                        "--ribs", "8"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert validate_fmu(str(out)) == []
    for args, message in ((["x.zip", "--tire", "front_120_70_ZR17"], "an FMU's file name ends in .fmu"),
                          ([str(tmp_path / "y.fmu"), "--tire", "no_such_tire"], "no_such_tire"),
                          ([str(tmp_path / "z.fmu"), "--tire", "front_120_70_ZR17", "--ribs", "0"], "option --ribs")):
        r = subprocess.run([sys.executable, "-m", "tirelab.cli", "fmu", "export", *args], capture_output=True, text=True)
        assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "y.fmu").exists() and not (tmp_path / "z.fmu").exists()


def test_a_missing_library_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setenv(fmu.LIBRARY_VARIABLE, str(tmp_path / "none.so"))
    with pytest.raises(tirelab.errors.TirelabError, match="is not built: run 'make fmu'"):
        fmu.export("rear_180_55_ZR17", tmp_path / "r.fmu")
