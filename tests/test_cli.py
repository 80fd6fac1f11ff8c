"""The command line: each command, its files, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest


def tirelab(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "tirelab.cli", *map(str, args)], capture_output=True, text=True, cwd=cwd)


def test_help_everywhere():
    """Every command's help (in this process: the commands' start-up is
    tested through a subprocess by the others)."""
    from typer.testing import CliRunner

    from tirelab.cli import app

    runner = CliRunner()
    assert "Usage" in tirelab("--help").stdout
    for cmd in ([], ["thermal"], ["telemetry", "slalom"], ["telemetry", "corner"], ["telemetry", "straight"],
                ["tires", "list"], ["tires", "show"], ["demo"], ["mechanics", "curves"], ["mechanics", "run"], ["ride"],
                ["study", "run"], ["study", "status"], ["study", "report"], ["report"], ["characterize"]):
        r = runner.invoke(app, [*cmd, "--help"])
        assert r.exit_code == 0 and "Usage" in r.output, (cmd, r.output)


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
    r = tirelab("telemetry", "straight", "--t-air", "30 degC", "--t-track", "50 degC", "--out", tmp_path / "st.csv",
                "--top-speed", "80 km/h")
    assert r.returncode == 0 and (tmp_path / "st.csv").exists()
    first = (tmp_path / "st.csv").read_text().splitlines()[1].split(",")
    assert [float(x) for x in first[-2:]] == pytest.approx([30.0, 50.0])


@pytest.mark.parametrize("args, message", [
    (["thermal", "missing.csv", "--tire", "rear_180_55_ZR17"], "missing.csv: no such file"),
    (["thermal", "x.csv", "--tire", "nosuchtire"], "unknown tire 'nosuchtire'"),
    (["telemetry", "slalom", "--out", "x.csv", "--speed", "fast"], "option --speed"),
    (["telemetry", "corner", "--out", "x.csv", "--speed", "300 km/h", "--radius", "10 m"], "above 1.5 g"),
    # usage errors: one line too, with where to look
    (["thermal"], "Missing argument 'telemetry'. (see 'tirelab thermal --help')"),
    (["nosuch"], "No such command 'nosuch'"),
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--ribs", "nine"], "'--ribs'"),
    # the run's settings name their option, not the tire file
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--ribs", "0"], "option --ribs: 0: a tire has 1 to 16 ribs"),
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--sectors", "-5"], "option --sectors: -5: use 1"),
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--dt", "0.1"], "option --dt = '0.1': '0.1' needs a unit"),
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--dt", "10 s", "--out", "new"],
     "option --dt: 10 s: longer than the inputs"),
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--out", "s.csv"], "option --out: s.csv is a file"),
    (["thermal", "s.csv", "--tire", "rear_180_55_ZR17", "--out", "s.csv/sub"], "is under s.csv, which is a file"),
    (["telemetry", "slalom", "--out", "y.csv", "--rate", "inf Hz"], "option --rate = 'inf Hz': must be finite"),
    (["telemetry", "slalom", "--out", "y.csv", "--rate", "100"], "option --rate = '100': '100' needs a unit"),
])
def test_errors_are_one_line_with_status_2(tmp_path, args, message, slalom_5s):
    (tmp_path / "x.csv").write_text("t[s],Fz[N]\n0,1\n1,1\n")
    shutil.copy(slalom_5s, tmp_path / "s.csv")
    r = tirelab(*args, cwd=tmp_path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tirelab: error:") and message in lines[0], r.stderr
    assert not (tmp_path / "new").exists() and not (tmp_path / "y.csv").exists(), "a failed run wrote something"


@pytest.fixture(scope="module")
def slalom_5s(tmp_path_factory):
    path = tmp_path_factory.mktemp("tel") / "s.csv"
    r = tirelab("telemetry", "slalom", "--duration", "5 s", "--out", path)
    assert r.returncode == 0, r.stderr
    return path


def test_version():
    from importlib.metadata import version

    r = tirelab("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"tirelab {version('tirelab')}"


def test_interrupt_says_so_and_leaves_nothing(tmp_path, slalom_5s):
    """Ctrl-C during a run: one line, exit status 130, no results folder."""
    long = tmp_path / "long.csv"
    assert tirelab("telemetry", "slalom", "--duration", "600 s", "--out", long).returncode == 0
    p = subprocess.Popen([sys.executable, "-m", "tirelab.cli", "thermal", str(long), "--tire", "rear_180_55_ZR17",
                          "--sectors", "60", "--out", str(tmp_path / "res")], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    # Interrupt once it is running, not while it imports (a loaded machine
    # takes seconds to import): 3 s of its own CPU time, at most 60 s of waiting.
    clock = os.sysconf("SC_CLK_TCK")
    for _ in range(600):
        fields = Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()
        if (int(fields[11]) + int(fields[12])) / clock > 3.0 or p.poll() is not None:
            break
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert err.strip() == "tirelab: interrupted"
    assert not (tmp_path / "res").exists()


def test_a_killed_write_is_cleaned_by_the_next(tmp_path, slalom_5s):
    """A write killed half-way leaves its temporary folder: the next write
    into that folder removes it."""
    res = tmp_path / "res"
    (res / ".tmp-killed").mkdir(parents=True)
    (res / ".tmp-killed" / "channels.csv").write_text("half")
    r = tirelab("thermal", slalom_5s, "--tire", "rear_180_55_ZR17", "--out", res, "--no-figures")
    assert r.returncode == 0, r.stderr
    assert not list(res.glob(".tmp-*")) and (res / "summary.json").exists()


def test_demo(tmp_path):
    """The demo rides the Pre-Moto3 through the slalom on both lines and a
    race stint from warmers, then runs a study and writes its report
    (short ones here)."""
    study = tmp_path / "s.yaml"
    study.write_text("name: s\nbase: {maneuver: {kind: straight, length: 30 m, speed: 12 m/s}}\n"
                     "factors: {tires.rear.inflation.pressure: [1.7 bar, 2.1 bar]}\n")
    r = tirelab("demo", "--out", tmp_path / "demo", "--cones", "3", "--laps", "1", "--study", study)
    assert r.returncode == 0, r.stderr
    for name in ("table.csv", "report.html", "figures/temperatures.png"):
        assert (tmp_path / "demo" / "study" / name).is_file(), name
    for run in ("slalom_tight", "slalom_wide", "race_stint"):
        for name in ("vehicle.csv", "front.csv", "rear.csv", "ride.png", "summary.json"):
            assert (tmp_path / "demo" / run / name).exists()
    summary = json.loads((tmp_path / "demo" / "summary.json").read_text())
    assert set(summary) == {"pre_moto3 slalom tight", "pre_moto3 slalom wide", "pre_moto3_moto3_tires 1 lap from warmers"}
    assert all(s["crashed"] is None and s["rear"]["mean_abs_Fy[N]"] > 10 for s in summary.values())
    assert "rides: rear and front tires" in r.stdout


def test_ride_command_and_its_bad_options(tmp_path):
    r = tirelab("ride", "pre_moto3", "--maneuver", "straight", "--length", "60 m", "--speed", "12 m/s",
                "--out", tmp_path / "ride")
    assert r.returncode == 0, r.stderr
    head = (tmp_path / "ride" / "vehicle.csv").read_text().splitlines()[0]
    assert head.startswith("t[s],x[m],y[m],heading[deg],speed[m/s]")
    r = tirelab("ride", "pre_moto3", "--maneuver", "steady-turn", "--radius", "20", "--out", tmp_path / "x")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--radius" in r.stderr
    r = tirelab("ride", "moto4", "--out", tmp_path / "x")
    assert r.returncode == 2 and "unknown bike 'moto4'" in r.stderr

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
