"""From a logger's channels back to the tires: a known ride (the multibody
bike and rider on a lap), reduced to what a logger records (speed, lean,
ground-plane accelerations, yaw rate: 20 Hz, an AiM export's signs, units
and rounding), read and mapped by the AiM profile, and turned back into
both tires' inputs and temperatures by the quasi-steady estimator and by
the ride's replay. Tolerances: docs/validation.md, "Logger files"."""

import numpy as np
import pytest

import tirelab
from tirelab import loggers
from tirelab.loggers import estimate
from tirelab.vehicle import Bike, maneuvers as mv, ride

G0 = 9.80665


@pytest.fixture(scope="module")
def known(tmp_path_factory):
    bike = Bike.load("pre_moto3_moto3_tires")
    r = ride(bike, mv.lap("test_circuit", lateral_acceleration="6 m/s^2", top_speed="30 m/s"))
    assert r.crashed is None
    v = r.vehicle.iloc[::5]  # 100 Hz records -> 20 Hz
    rows = ['"Format","AiM CSV File"', '"Session","replay test"', '"Sample Rate","20"', "",
            '"Time","GPS Speed","Lean Angle","GPS LatAcc","GPS LonAcc","GPS Gyro"', '"s","km/h","deg","g","g","deg/s"', ""]
    for t, s in v.iterrows():  # AiM: lateral acceleration and yaw rate positive turning right
        rows.append(f'"{t:.3f}","{s.speed * 3.6:.2f}","{np.degrees(s.roll):.2f}","{-s.ay / G0:.3f}",'
                    f'"{s.ax / G0:.3f}","{-np.degrees(s.yaw_rate):.2f}"')
    path = tmp_path_factory.mktemp("log") / "lap.csv"
    path.write_text("\n".join(rows) + "\n")
    return bike, r, path


def _at(table, t, column):
    return np.interp(t, table.index.to_numpy() - table.index[0], table[column].to_numpy())


def test_the_estimate_recovers_loads_forces_and_temperatures_of_the_ride(known):
    bike, r, path = known
    inputs = loggers.tire_inputs(path, "aim", bike=bike)
    for end, tire in (("front", r.front), ("rear", r.rear)):
        est, ref = inputs[end].data, tire.table
        t = est["t"].to_numpy()
        for c, share in (("Fz", 0.20), ("Fy", 0.12)):
            err = np.sqrt(np.mean((est[c].to_numpy() - _at(ref, t, c)) ** 2))
            rms = np.sqrt(np.mean(_at(ref, t, c) ** 2))
            print(f"{end} {c}: rms error {err:.0f} N of rms {rms:.0f} N ({100 * err / rms:.1f} %)")
            assert err < share * rms
        assert np.sqrt(np.mean((est["camber"].to_numpy() - _at(ref, t, "camber")) ** 2)) < np.radians(0.5)
        # signed: a mirrored lap (a flipped channel) would have the same rms and temperatures
        corr = np.corrcoef(est["Fy"].to_numpy(), _at(ref, t, "Fy"))[0, 1]
        print(f"{end} Fy: correlation with the ride's {corr:.3f}")
        assert corr > 0.95
        res = tirelab.simulate_tire(bike.tires[end], inputs[end], mechanics="mf", coupled=True)
        for c in ("T_tread_core", "T_tread_surface"):
            a = res.channels[c].to_numpy()
            b = _at(ref, res.channels.index.to_numpy(), c)
            rise = b[-1] - b[0]
            print(f"{end} {c}: final {a[-1] - 273.15:.2f} against {b[-1] - 273.15:.2f} degC (rise {rise:.2f} K), "
                  f"largest difference {np.max(np.abs(a - b)):.2f} K")
            assert abs(a[-1] - b[-1]) < 0.15 * rise
            assert np.max(np.abs(a - b)) < (0.3 if c == "T_tread_surface" else 0.15) * rise


def test_the_replay_rides_the_logged_lap_again_to_the_same_temperatures(known):
    bike, r, path = known
    mapped = loggers.map_channels(loggers.read(path), "aim")
    again = ride(bike, mv.replay(estimate.trace(mapped), bike=bike))
    assert again.crashed is None
    for end in ("front", "rear"):
        a, b = getattr(again, end).table, getattr(r, end).table
        for c in ("Fz", "Fy"):
            ra, rb = np.sqrt(np.mean(a[c] ** 2)), np.sqrt(np.mean(b[c] ** 2))
            print(f"replay {end} {c}: rms {ra:.0f} against {rb:.0f} N")
            assert abs(ra - rb) < 0.1 * rb
        # signed, by distance along the lap (the replay starts 20 m earlier and rides its own pace)
        sa = np.cumsum(again.vehicle["speed"].to_numpy()) * 0.01 - 20.0
        sb = np.cumsum(r.vehicle["speed"].to_numpy()) * 0.01
        grid = np.linspace(50.0, min(sa[-1], sb[-1]) - 10.0, 2000)
        corr = np.corrcoef(np.interp(grid, sa, a["Fy"].to_numpy()), np.interp(grid, sb, b["Fy"].to_numpy()))[0, 1]
        print(f"replay {end} Fy by distance: correlation with the ride's {corr:.3f}")
        assert corr > 0.9
        for c in ("T_tread_core", "T_tread_surface"):
            rise = b[c].iloc[-1] - b[c].iloc[0]
            print(f"replay {end} {c}: final {a[c].iloc[-1] - 273.15:.2f} against {b[c].iloc[-1] - 273.15:.2f} degC "
                  f"(rise {rise:.2f} K)")
            assert abs(a[c].iloc[-1] - b[c].iloc[-1]) < 0.2 * rise


def test_the_gps_path_at_the_logged_speed_rides_the_lap_again(known, tmp_path):
    """The ride's path as a 10 Hz GPS would log it (latitude and longitude
    about 45 deg N, 0.5 m of noise on each fix), the speed at 20 Hz:
    followed by the rider at the logged speed, the same lap to the same
    temperatures."""
    bike, r, _ = known
    v = r.vehicle.iloc[::10]
    rng = np.random.default_rng(7)
    earth, lat0 = 6371008.8, np.radians(45.0)
    x = v["x"].to_numpy() + rng.normal(0, 0.5, len(v))
    y = v["y"].to_numpy() + rng.normal(0, 0.5, len(v))
    lat = np.degrees(lat0 + y / earth)
    lon = np.degrees(x / (earth * np.cos(lat0)))
    rows = ['"Format","AiM CSV File"', '"Sample Rate","10"', "",
            '"Time","GPS Speed","GPS Latitude","GPS Longitude"', '"s","km/h","deg","deg"', ""]
    rows += [f'"{t:.3f}","{s * 3.6:.2f}","{la:.8f}","{lo:.8f}"' for t, s, la, lo in zip(v.index, v["speed"], lat, lon)]
    path = tmp_path / "gps.csv"
    path.write_text("\n".join(rows) + "\n")
    mapped = loggers.map_channels(loggers.read(path), "aim")
    m = estimate.gps_maneuver(mapped)
    ridden = float(np.sum(np.hypot(np.diff(v["x"]), np.diff(v["y"]))))
    assert abs(m.length - 20 - ridden) < 0.01 * ridden  # after the 20 m lead-in, the distance ridden
    again = ride(bike, m)
    assert again.crashed is None
    for end in ("front", "rear"):
        a, b = getattr(again, end).table, getattr(r, end).table
        for c in ("T_tread_core", "T_tread_surface"):
            rise = b[c].iloc[-1] - b[c].iloc[0]
            print(f"GPS {end} {c}: final {a[c].iloc[-1] - 273.15:.2f} against {b[c].iloc[-1] - 273.15:.2f} degC "
                  f"(rise {rise:.2f} K)")
            assert abs(a[c].iloc[-1] - b[c].iloc[-1]) < 0.2 * rise
