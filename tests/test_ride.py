"""Riding the Pre-Moto3: maneuvers built and ridden, what the result holds,
a crash as a result, a wheel in the air as a normal case, and bad input."""

import re

import numpy as np
import pytest

import tirelab
from tirelab import _core
from tirelab.errors import ParameterError
from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle.rides import TIRE_CHANNELS, VEHICLE_CHANNELS, ride

#: No probe is fitted by default: its channels are NaN in `forces`.
PROBE = ("T_probe_left", "T_probe_centre", "T_probe_right")


@pytest.fixture(scope="module")
def slaloms():
    return {line: ride("pre_moto3", mv.slalom(line=line, cones=6)) for line in ("tight", "wide")}


def test_both_slalom_lines_are_ridden_on_the_line(slaloms):
    for line, r in slaloms.items():
        assert r.crashed is None, line
        v = r.vehicle
        # Within the 1.5 m clearance at the apexes (measured 0.77 and 0.74 m:
        # the rider follows the plan's braking and drive, 0.44 and 0.47 m
        # when a PI alone lagged it).
        assert v["lateral_error"].abs().max() < 1.0
        # Past the last cone: the path's length, at the target speeds.
        assert v["station"].iloc[-1] > r.maneuver.length - 20
        assert set(VEHICLE_CHANNELS) - {"t"} <= set(v.columns) and {"ax", "ay"} <= set(v.columns)
        assert list(r.front.table.columns) == list(TIRE_CHANNELS)
        assert np.isfinite(r.rear.forces.drop(columns=list(PROBE)).to_numpy()).all()
    # The wide line leans further and loads the tires sideways more.
    assert slaloms["wide"].vehicle["roll"].abs().max() > slaloms["tight"].vehicle["roll"].abs().max()
    assert slaloms["wide"].rear.forces["Fy"].abs().mean() > slaloms["tight"].rear.forces["Fy"].abs().mean()


def test_the_tires_heat_and_the_summary_says_so(slaloms):
    s = slaloms["tight"].summary()
    for end in ("front", "rear"):
        assert s[end]["peak_T_tread_core[degC]"] > 25.0  # from 25 degC
        assert s[end]["dissipated[J]"]["sliding"] > 0
        # A slalom from 25 degC never reaches the window: no warm-up, no time in it.
        assert s[end]["warm_up_time[s]"] is None and s[end]["time_in_window[s]"] == 0.0
    assert s["crashed"] is None and s["mean_speed[m/s]"] > 5


def test_the_summary_times_the_window_by_the_tread_core():
    """Warm-up time and time in the window are the tread core's against the
    compound's window (`metrics.window_summary`): from 100 degC, inside the
    80-110 window from the start, a straight of a few seconds is all in it."""
    r = ride("pre_moto3", mv.straight(length="60 m", speed="12 m/s"), initial_temperature="100 degC")
    for end in ("front", "rear"):
        s = r.summary()[end]
        duration = r.summary()["duration[s]"]
        assert s["warm_up_time[s]"] == 0.0
        assert s["time_in_window[s]"] == pytest.approx(duration, abs=0.02), (end, s, duration)


def test_the_names_the_issue_gives(slaloms):
    """The names scripts use, the vehicle's channels in SI (t a column too;
    angles in rad in memory, in deg in the files, with their units)."""
    assert tirelab.ride is ride and tirelab.vehicle.maneuvers.slalom is mv.slalom
    r = slaloms["tight"]
    v = r.vehicle
    for name, unit in (("t", "s"), ("roll", "rad"), ("steer", "rad"), ("speed", "m/s"), ("body_lean", "rad"),
                       ("body_lean_torque", "N*m"), ("steer_torque", "N*m"), ("yaw_rate", "rad/s")):
        assert name in v.columns and v.attrs["units"][name] == unit, name
    assert np.array_equal(v["t"].to_numpy(), v.index.to_numpy())
    assert 0.2 < v["roll"].abs().max() < 1.2  # radians: a slalom's lean
    assert abs(v["speed"].mean() - r.maneuver.speed.mean()) < 0.1 * r.maneuver.speed.mean()
    written = r.files()["vehicle"]
    assert {"t[s]", "roll[deg]", "body_lean[deg]", "body_lean_torque[N*m]"} <= set(written.columns)
    assert "t[s]" == written.columns[0] and list(written.columns).count("t[s]") == 1
    np.testing.assert_allclose(written["roll[deg]"], np.degrees(v["roll"]))


def test_a_turn_beyond_grip_is_a_crash_not_an_error():
    r = ride("pre_moto3", mv.steady_turn(radius="20 m", speed="16.5 m/s", duration="8 s"))  # 1.39 g
    assert r.crashed is not None
    assert str(r.crashed).startswith(f"crashed at t = {r.crashed.t:.1f} s: fell over at")
    assert "saturated" in r.crashed.reason
    assert r.vehicle.index[-1] == pytest.approx(r.crashed.t, abs=0.011)


def test_a_wheel_in_the_air_is_a_normal_case():
    """Full throttle from 5 m/s lifts the front (a wheelie): its load is 0,
    the ride goes on, the rider eases the drive."""
    r = ride("pre_moto3", mv.straight(length="120 m", speed="5 m/s", final_speed="30 m/s", acceleration="10 m/s^2"))
    assert r.crashed is None
    assert (r.front.inputs["Fz"] == 0).any()
    assert np.isfinite(r.front.forces.drop(columns=list(PROBE)).to_numpy()).all()


def test_hard_braking_stops_without_flipping():
    r = ride("pre_moto3", mv.straight(length="120 m", speed="25 m/s", final_speed="2 m/s", braking="12 m/s^2"))
    assert r.crashed is None
    assert r.vehicle["speed"].iloc[-1] < 5 and r.vehicle["speed"].min() > 0


@pytest.mark.parametrize("build, message", [
    (lambda: mv.slalom(cones=1), "a slalom needs 2 cones or more"),
    (lambda: mv.slalom(line="medium"), "line = 'medium': one of tight, wide"),
    (lambda: mv.slalom(apex_radius="60 m", cone_spacing="10 m"), "cannot pass cones"),
    (lambda: mv.steady_turn(radius="10 m", speed="20 m/s"), "above 1.5 g"),
    (lambda: mv.slalom(speed="-3 m/s"), "speed"),
    (lambda: ride("meijaard_benchmark", mv.straight()), "benchmark bike"),
])
def test_bad_maneuvers_are_one_line_errors(build, message):
    with pytest.raises(ParameterError, match=message) as e:
        build()
    assert "\n" not in str(e.value)


def test_a_lap_of_the_test_circuit_stays_on_the_track():
    m = mv.lap("test_circuit")
    assert 800 < m.length < 830
    r = ride("pre_moto3", m)
    assert r.crashed is None
    assert r.vehicle["lateral_error"].abs().max() < 5.0  # half the track's 10 m width
    assert r.vehicle["station"].iloc[-1] > m.length - 60


def test_a_replay_leans_as_the_trace_did():
    """A trace of speed and lean becomes a line; ridden, the lean follows
    the trace (within 5 deg rms of a 25 deg swing, the rider's lag)."""
    import pandas as pd

    t = np.arange(0, 20, 0.01)
    lean = np.radians(25) * np.sin(2 * np.pi * t / 6)
    r = ride("pre_moto3", mv.replay(pd.DataFrame({"t": t, "speed": 15 + 3 * np.sin(t / 3), "lean": lean})))
    assert r.crashed is None
    v = r.vehicle
    when = v.index.to_numpy() - 20 / 15  # the 20 m lead-in at 15 m/s
    late = when > 3
    error = v["roll"].to_numpy()[late] - np.interp(when[late], t, lean)
    assert np.degrees(np.sqrt(np.mean(error ** 2))) < 5


@pytest.mark.parametrize("text, message", [
    ("x[m],y[m]\n1,2\n", "4 centerline points or more"),
    ("x[m],z[m]\n0,0\n1,0\n1,1\n0,1\n", "no column 'y'"),
    ("x[m],y[m]\n0,0\n10,0\nten,10\n0,10\n", "column 'x[m]', row 2 (line 4): not a finite number"),
    ("x[m],y[m]\n0,0\n0,0\n10,10\n0,10\n", "points 0 and 1 coincide"),
    ("x[kg],y[m]\n0,0\n10,0\n10,10\n0,10\n", "column 'x[kg]'"),
    ("x[m],y[m],width[m]\n0,0,8\n10,0,8\n10,10,0\n0,10,8\n", "column 'width', row 2: 0 m, must be positive"),
])
def test_bad_track_files_name_the_file_column_and_row(tmp_path, text, message):
    path = tmp_path / "track.csv"
    path.write_text(text)
    with pytest.raises(ParameterError, match=re.escape(message)) as e:
        mv.lap(path)
    assert str(path) in str(e.value) and "\n" not in str(e.value)


def test_a_replay_at_standstill_or_beyond_70_deg_is_refused(tmp_path):
    path = tmp_path / "trace.csv"
    path.write_text("t[s],speed[km/h],lean[deg]\n0,40,0\n1,40,75\n")
    with pytest.raises(ParameterError, match="lean at row 1 is 75 deg"):
        mv.replay(path)
    path.write_text("t[s],speed[km/h],lean[deg]\n0,40,0\n1,0,5\n")
    with pytest.raises(ParameterError, match="speed at row 1"):
        mv.replay(path)


def test_rider_gains_are_data_and_overrides_take_units(tmp_path):
    import yaml

    from tirelab.vehicle import Bike
    from tirelab.vehicle.rides import _gains

    assert _gains(Bike.load("pre_moto3"), None).roll == 150.0
    assert _gains(Bike.load("pre_moto3"), {"preview": "800 ms"}).preview == pytest.approx(0.8)
    path = tmp_path / "bike.yaml"
    path.write_text(yaml.safe_dump({"base": "pre_moto3", "rider": {"gains": {"roll": "90 N*m/rad"}}}))
    assert _gains(Bike.load(path), None).roll == pytest.approx(90.0)
    path.write_text(yaml.safe_dump({"base": "pre_moto3", "rider": {"gains": {"roll": "90 m/s"}}}))
    with pytest.raises(ParameterError, match="rider.gains.roll"):
        Bike.load(path)
    with pytest.raises(ParameterError, match="gains key 'rol'"):
        _gains(Bike.load("pre_moto3"), {"rol": 3})


def test_a_slippery_road_is_a_crash_where_a_dry_one_is_not():
    """0.5 g on a 40 m circle: held on the tires' own road, a lowside at 0.3
    of its grip (the road's factor on both tires' friction)."""
    turn = mv.steady_turn(radius="40 m", speed="14 m/s", duration="6 s")
    assert ride("pre_moto3", turn).crashed is None
    slippery = ride("pre_moto3", turn, road_grip=0.3)
    assert slippery.crashed is not None and "saturated" in slippery.crashed.reason
    with pytest.raises(ParameterError, match="road_grip"):
        ride("pre_moto3", turn, road_grip=0.0)


@pytest.mark.parametrize("bike", ["pre_moto3", "pre_moto3_fork_24.8", "pre_moto3_swingarm_526", "pre_moto3_moto3_tires"])
def test_the_default_gains_ride_every_shipped_bike_from_5_to_40_m_s(bike):
    """Steady turns at a third of g at 5 and 40 m/s and lane changes (3.5 m,
    at most 0.61 g on the line) at 5 and 40 m/s: no crash, and over the last 5 s of each turn the roll within 2 deg
    rms of the rider's target (measured 1.2-1.3 deg at 5 m/s, where the
    pure pursuit hunts slowly, and 1.2-1.3 deg at 40 m/s). With the arms'
    steering damping at 4 N m s/rad instead of 6 the Pre-Moto3 wobbles at
    8.9 Hz at 40 m/s (2.6 deg rms): docs/physics.md, section 18."""
    for v in (5, 40):
        r = ride(bike, mv.steady_turn(radius=f"{v * v / 3.0} m", speed=f"{v} m/s", duration="10 s"))
        assert r.crashed is None, (v, r.crashed)
        late = r.vehicle.index > 5
        error = np.degrees((r.vehicle["roll"] - r.vehicle["target_roll"])[late])
        assert np.sqrt(np.mean(error ** 2)) < 2.0, v
    for v, bound in ((5, 0.5), (40, 2.5)):  # the 1 s preview cuts a fast change: measured 0.15-0.26 and 1.8 m
        lane = ride(bike, mv.lane_change(speed=f"{v} m/s"))
        assert lane.crashed is None and lane.vehicle["lateral_error"].abs().max() < bound, v


def test_a_ride_tire_is_a_tire_result_and_its_inputs_replay(slaloms):
    """`.forces` and `.channels` have the columns `simulate_tire` gives (but
    the patch's lateral centre, which the ride does not record), and the
    rear tire run on its own from the ride's recorded inputs (10 ms rows:
    `telemetry()`) heats as it did on the bike: measured within 1.4 mK of a
    2.08 K rise at the tread surface and 0.9 Pa of an 83 Pa pressure rise
    (the rim takes some of the air's heat)."""
    r = slaloms["tight"]
    tire = r.bike.tires["rear"]
    alone = tirelab.simulate_tire(tire, r.rear.telemetry(), output_interval="0.1 s",
                                  initial_temperature=r.rear.forces["T_tread_core"].iloc[0])
    assert list(r.rear.forces.columns) == list(alone.forces.columns)
    # A ride records no rib field (no patch centre), but the infrared channels.
    assert list(r.rear.channels.columns) == [c for c in alone.channels.columns if c != "patch_y_centre"]
    assert "T_ir_centre" in r.rear.channels and "T_probe_centre" not in r.rear.channels
    assert list(r.rear.inputs.columns) == list(_core.INPUT_CHANNELS)
    ride_ch, alone_ch = r.rear.channels, alone.channels
    for column, bound in (("T_tread_surface", 0.01), ("T_tread_core", 0.01), ("p_inner_air", 5.0)):
        on_bike = ride_ch[column].reindex(alone_ch.index, method="nearest")
        rise = ride_ch[column].iloc[-1] - ride_ch[column].iloc[0]
        assert rise > 10 * bound and (alone_ch[column] - on_bike).abs().max() < bound, column
