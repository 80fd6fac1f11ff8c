"""The command line: each command, its files, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def tirelab(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "tirelab.cli", *map(str, args)], capture_output=True, text=True, cwd=cwd)


def test_help_everywhere():
    for cmd in ([], ["thermal"], ["telemetry", "slalom"], ["telemetry", "corner"], ["telemetry", "straight"],
                ["tires", "list"], ["tires", "show"], ["demo"], ["mechanics", "curves"], ["mechanics", "run"]):
        r = tirelab(*cmd, "--help")
        assert r.returncode == 0 and "Usage" in r.stdout, cmd


def test_tires_list_and_show():
    r = tirelab("tires", "list")
    assert r.returncode == 0 and "rear_180_55_ZR17" in r.stdout and "front_120_70_ZR17" in r.stdout
    r = tirelab("tires", "show", "front_120_70_ZR17")
    assert r.returncode == 0 and "crown_radius: 60 mm" in r.stdout and "unloaded_radius: 299.9 mm" in r.stdout


def test_generate_then_run(tmp_path):
    tel = tmp_path / "corner.parquet"
    r = tirelab("telemetry", "corner", "--out", tel, "--speed", "50 km/h", "--radius", "25 m", "--duration", "8 s")
    assert r.returncode == 0, r.stderr
    r = tirelab("thermal", tel, "--tire", "rear_180_55_ZR17", "--out", tmp_path / "res", "--ribs", "8",
                "--initial-temperature", "60 degC", "--no-figures")
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "res" / "summary.json").read_text())
    assert summary["ribs"] == 8
    assert summary["layers"]["T_tread_core"]["peak[degC]"] >= 59.0
    r = tirelab("thermal", tel, "--tire", "front_120_70_ZR17", "--out", tmp_path / "rot", "--ribs", "4", "--sectors", "36",
                "--no-figures")
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "rot" / "summary.json").read_text())["mode"] == "rotating"
    r = tirelab("telemetry", "slalom", "--out", tmp_path / "s.csv", "--wheel", "both", "--duration", "5 s", "--line", "wide")
    assert r.returncode == 0 and (tmp_path / "s_front.csv").exists() and (tmp_path / "s_rear.csv").exists()
    r = tirelab("telemetry", "--t-air", "30 degC", "--t-track", "50 degC", "straight", "--out", tmp_path / "st.csv",
                "--top-speed", "80 km/h")
    assert r.returncode == 0 and (tmp_path / "st.csv").exists()
    first = (tmp_path / "st.csv").read_text().splitlines()[1].split(",")
    assert [float(x) for x in first[-2:]] == pytest.approx([30.0, 50.0])


@pytest.mark.parametrize("args, message", [
    (["thermal", "missing.csv", "--tire", "rear_180_55_ZR17"], "missing.csv: no such file"),
    (["thermal", "x.csv", "--tire", "nosuchtire"], "unknown tire 'nosuchtire'"),
    (["telemetry", "slalom", "--out", "x.csv", "--speed", "fast"], "option --speed"),
    (["telemetry", "corner", "--out", "x.csv", "--speed", "300 km/h", "--radius", "10 m"], "above 1.5 g"),
])
def test_errors_are_one_line_with_status_2(tmp_path, args, message):
    (tmp_path / "x.csv").write_text("t[s],Fz[N]\n0,1\n1,1\n")
    r = tirelab(*args, cwd=tmp_path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tirelab: error:") and message in lines[0], r.stderr


def test_demo(tmp_path):
    r = tirelab("demo", "--out", tmp_path / "demo", "--duration", "10 s")
    assert r.returncode == 0, r.stderr
    for wheel in ("front", "rear"):
        assert (tmp_path / "demo" / wheel / "temperatures.png").exists()
    summary = json.loads((tmp_path / "demo" / "summary.json").read_text())
    assert set(summary) == {"front", "rear", "front coupled", "rear coupled"} and summary["rear"]["tire"] == "rear_180_55_ZR17"
    assert summary["rear coupled"]["mechanics"]["peak |Fy| [N]"] > 100
    assert (tmp_path / "demo" / "rear_curves.png").exists() and (tmp_path / "demo" / "rear_coupled" / "channels.csv").exists()
    assert "tread core against the compound window" in r.stdout


def test_mechanics_curves_and_run(tmp_path):
    r = tirelab("mechanics", "curves", "--tire", "front_120_70_ZR17", "--cambers", "0 deg,40 deg", "--loads", "400 N,700 N",
                "--out", tmp_path / "curves")
    assert r.returncode == 0, r.stderr
    import pandas as pd

    curves = pd.read_csv(tmp_path / "curves" / "curves.csv")
    assert set(curves["camber[deg]"].round(6)) == {0.0, 40.0} and set(curves["Fz[N]"]) == {400.0, 700.0}
    assert (tmp_path / "curves" / "curves.png").stat().st_size > 10_000
    tel = tmp_path / "slalom.csv"
    assert tirelab("telemetry", "slalom", "--out", tel, "--duration", "6 s").returncode == 0
    for extra in (["--coupled"], ["--brush"]):
        r = tirelab("mechanics", "run", tel, "--tire", "rear_180_55_ZR17", "--out", tmp_path / extra[0][2:], "--ribs", "4",
                    "--no-figures", *extra)
        assert r.returncode == 0, r.stderr
        channels = pd.read_csv(tmp_path / extra[0][2:] / "channels.csv")
        assert {"Fy[N]", "Mz[N*m]", "grip[-]", "friction_power[W]"} <= set(channels.columns)
        assert channels["Fy[N]"].abs().max() > 100


def test_mechanics_errors_are_one_line(tmp_path):
    bad = tmp_path / "bad.tir"
    bad.write_text("[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = abc\n")
    r = tirelab("mechanics", "curves", "--tire", bad)
    assert r.returncode == 2 and "line 4, [DIMENSION] UNLOADED_RADIUS: 'abc' is not a number" in r.stderr
    assert "Traceback" not in r.stderr
    r = tirelab("mechanics", "curves", "--tire", "no_such_tire")
    assert r.returncode == 2 and "no such .tir file" in r.stderr
