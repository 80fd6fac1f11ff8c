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
from fmpy import read_model_description  # noqa: E402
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


def test_simulated_by_fmpy_on_the_slalom_it_matches_simulate_tire_to_1e_9(rear_fmu):
    """The generator's 20 s slalom (rear tire): `simulate_tire` steps the
    tire component at MECHANICS_DT at the inputs' mean over each step (their
    midpoint value: the samples are 10 ms apart) and records each thermal
    step. FMPy's `simulate_fmu` runs the FMU at communication steps of
    MECHANICS_DT, setting the inputs at each step's start from a table: the
    table holds at each step's start the inputs' midpoint value. A thermal
    step's mechanics are then the time mean of its steps' outputs, its state
    (grip, pressure, temperatures) the last step's. The patch is left out:
    a step's output carries the patch at that step's load, a record the
    thermal step's, at its mean load, a different quantity by design."""
    from tirelab.coupled import DEFAULT_DT, MECHANICS_DT

    tire = tirelab.Tire.load("rear_180_55_ZR17")
    tel = tirelab.maneuvers.slalom(duration=20)["rear"]
    ref = simulate_tire(tire, tel, mechanics="mf", coupled=True).forces
    h, thermal_dt = MECHANICS_DT, DEFAULT_DT["averaged"]
    per = int(round(thermal_dt / h))
    t, inputs = tel.data["t"].to_numpy(), list(_core.WHEEL_INPUTS)
    starts = np.arange(int(round(t[-1] / h))) * h
    table = np.zeros(len(starts), dtype=[("time", "f8"), *((c, "f8") for c in inputs)])
    table["time"] = starts
    for c in inputs:
        table[c] = np.interp(starts + 0.5 * h, t, tel.data[c].to_numpy())
    md = read_model_description(str(rear_fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and not v.name.startswith("patch_")]
    air = float(tel.data["T_air"].iloc[0])  # simulate_tire starts the tire at the air's temperature
    res = fmpy.simulate_fmu(str(rear_fmu), stop_time=float(t[-1]), output_interval=h, input=table, output=outputs,
                            start_values={"initial_temperature": air, "initial_air_temperature": air})
    assert len(res) == len(starts) + 1 and res["time"][1] == pytest.approx(h)
    state = np.arange(len(outputs)) >= outputs.index("grip")  # TIRE_OUTPUTS: the mechanics, then the state
    n = len(ref) - 1
    for i, name in enumerate(outputs):
        steps = res[name][1:].reshape(n, per)
        got = np.concatenate([[res[name][0]], steps[:, -1] if state[i] else steps.mean(axis=1)])
        want = ref[name].to_numpy()
        assert np.max(np.abs(got - want)) <= 1e-9 * np.max(np.abs(want)), name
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
