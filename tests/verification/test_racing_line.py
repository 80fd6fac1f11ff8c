"""The racing line of a lap (`maneuvers.racing_line`, the minimum of the
integral of the squared curvature within the track less a margin) against
what is known of it: on a ring the line is the outer edge (curvature 1/r
falls with r, so every point goes as far out as it may); on the test
circuit it keeps within the track, turns less sharply than the centerline
and is faster at the same limits; its points' spacing converges."""

import math
import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from tirelab.errors import ParameterError
from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle.rides import ride


def ring(tmp_path, radius=50.0, width=10.0, points=120):
    th = np.linspace(0, 2 * np.pi, points, endpoint=False)
    path = tmp_path / "ring.csv"
    rows = "\n".join(f"{radius * math.cos(t):.9f},{radius * math.sin(t):.9f},{width}" for t in th)
    path.write_text("x[m],y[m],width[m]\n" + rows + "\n")
    return path


def test_on_a_ring_the_racing_line_is_the_outer_edge(tmp_path):
    """50 m ring, 10 m wide, 1 m margin: the line's radius is 54 m, to 1e-5
    m at its points (measured 1.1e-6, where the iteration stops) and 1e-3 m
    along the resampled path (the periodic spline's error through points 3 m
    apart on a 54 m circle)."""
    th = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    px, py = mv.racing_line(50 * np.cos(th), 50 * np.sin(th), np.full(th.size, 4.0))
    assert np.abs(np.hypot(px, py) - 54.0).max() < 1e-5
    m = mv.lap(ring(tmp_path), margin="1 m")
    assert np.abs(np.hypot(m.x, m.y) - 54.0).max() < 1e-3
    assert "racing line" in m.description
    centre = mv.lap(ring(tmp_path), line="centre")
    assert np.abs(np.hypot(centre.x, centre.y) - 50.0).max() < 1e-3
    assert np.median(m.speed) == pytest.approx(math.sqrt(8 * 54), rel=1e-3)  # v^2 / r at the lateral limit


def test_the_racing_line_on_the_test_circuit():
    """The line keeps within half the 10 m width less the 2.5 m margin (plus
    2 cm of the spline) and uses it; its sharpest bend is gentler than the
    centerline's (measured 0.0213 against 0.0227 1/m); at the same limits
    its lap is faster (measured 31.4 s against 34.4 s planned); and the rider
    rides it without a crash and on the track (measured at most 3.82 m from
    the centerline, 1.37 m off the line)."""
    racing, centre = mv.lap("test_circuit"), mv.lap("test_circuit", line="centre")
    assert "racing line" in racing.description  # the default, the file giving the width
    tree = cKDTree(np.c_[centre.x, centre.y])
    off, _ = tree.query(np.c_[racing.x, racing.y])
    assert 2.4 < off.max() < 2.5 + 0.02
    assert np.abs(racing.curvature()).max() < np.abs(centre.curvature()).max()
    lap_time = lambda m: float(np.sum(m.ds / m.speed))  # noqa: E731
    assert lap_time(racing) < 0.93 * lap_time(centre)
    r = ride("pre_moto3", racing)
    ridden, _ = tree.query(np.c_[r.vehicle["x"], r.vehicle["y"]])
    assert r.crashed is None and ridden.max() < 5.0


def test_the_line_converges_with_its_spacing():
    """The sharpest curvature of the line with points 6, 3 and 1.5 m apart:
    the differences fall by the ratio that docs/validation.md gives (about
    second order), and 3 m (the default) is within 0.2 % of 1.5 m."""
    cols = mv._read_columns(mv.Path(str(mv._track_path("test_circuit"))), {"x": "m", "y": "m"}, {"width": "m"}, "track")
    x, y, w = mv._resample_closed(cols["x"], cols["y"], "test_circuit", cols["width"])
    peak = []
    for spacing in (6.0, 3.0, 1.5):
        px, py = mv.racing_line(x, y, 0.5 * w - 1.0, spacing=spacing)
        fx, fy, _ = mv._resample_closed(px, py, "line")
        peak.append(np.abs(mv.Maneuver("line", fx, fy, np.zeros(fx.size)).curvature()).max())
    print("peak curvature", peak)
    assert abs(peak[1] - peak[2]) < 0.5 * abs(peak[0] - peak[1])
    assert abs(peak[1] / peak[2] - 1) < 2e-3


@pytest.mark.parametrize("kwargs, text, message", [
    ({}, "x[m],y[m]\n0,0\n10,0\n10,10\n0,10\n", None),
    ({"line": "racing"}, "x[m],y[m]\n0,0\n10,0\n10,10\n0,10\n", "the racing line needs the track's width"),
    ({"line": "fast"}, "x[m],y[m]\n0,0\n10,0\n10,10\n0,10\n", "line = 'fast': 'racing' or 'centre'"),
])
def test_the_line_asked_for(tmp_path, kwargs, text, message):
    path = tmp_path / "track.csv"
    path.write_text(text)
    if message is None:
        assert "centre line" in mv.lap(path, **kwargs).description  # no width: the centerline
        return
    with pytest.raises(ParameterError, match=re.escape(message)) as e:
        mv.lap(path, **kwargs)
    assert "\n" not in str(e.value)


def test_the_speed_profile_brakes_within_the_g_g_ellipse():
    """Braking into a bend whose curvature grows linearly (a clothoid, 0 to
    1/40 m over 100 m, then the arc): the fastest speed within the ellipse
    (a_x / b)^2 + (a_y / a_lat)^2 <= 1 solves d(v^2)/ds = 2 b sqrt(1 - (v^2
    kappa / a_lat)^2) backwards from the arc's speed sqrt(a_lat / kappa).
    Against that ODE integrated by scipy (solve_ivp, rtol 1e-10), the speed
    at the clothoid's start: the profile's backward pass is explicit Euler
    on v^2 (the ellipse read at the sample already known), so first order;
    observed order printed, and at ds 0.5 m within 0.3 % (measured
    0.075 %). Every sample respects the ellipse."""
    from scipy.integrate import solve_ivp

    a_lat, b, k_max, length = 10.0, 8.0, 1.0 / 40.0, 100.0
    kappa_of = lambda s: k_max * min(s, length) / length  # noqa: E731
    ode = solve_ivp(lambda s, w: [-2 * b * math.sqrt(max(0.0, 1 - (w[0] * kappa_of(s) / a_lat) ** 2))],
                    (length, 0.0), [a_lat / k_max], rtol=1e-10, atol=1e-10)
    exact = math.sqrt(ode.y[0, -1])
    errors = []
    for ds in (1.0, 0.5, 0.25):
        s = np.arange(0.0, length + 60.0 + ds / 2, ds)
        kappa = np.array([kappa_of(x) for x in s])
        v = mv.speed_profile(kappa, 80.0, a_lat, 5.0, b, ds=ds)
        errors.append(abs(v[0] - exact) / exact)
        ay = v * v * kappa
        ax = np.diff(v * v) / (2 * ds)
        share = (ax / np.where(ax < 0, b, 5.0)) ** 2 + (ay[1:] / a_lat) ** 2
        assert share.max() <= 1 + 1e-9
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    print(f"\nspeed profile into a clothoid: v0 {exact:.3f} m/s exact, errors {errors}, orders {orders}")
    assert errors[1] < 3e-3
    assert all(0.8 < p < 1.2 for p in orders)


def test_the_speed_profile_drives_out_within_the_g_g_ellipse():
    """The forward pass, the same way: out of a 1/40 m arc through a clothoid
    to the straight over 100 m, driving at 5 m/s^2 at most: d(v^2)/ds = 2 a
    sqrt(1 - (v^2 kappa / a_lat)^2) forwards from the arc's speed; the speed
    at the clothoid's end against scipy's solution, first order (printed),
    within 0.3 % at 0.5 m (measured 0.064 %)."""
    from scipy.integrate import solve_ivp

    a_lat, a, k_max, arc, length = 10.0, 5.0, 1.0 / 40.0, 20.0, 100.0
    kappa_of = lambda s: k_max * min(1.0, max(0.0, 1 - (s - arc) / length))  # noqa: E731
    ode = solve_ivp(lambda s, w: [2 * a * math.sqrt(max(0.0, 1 - (w[0] * kappa_of(s) / a_lat) ** 2))],
                    (arc, arc + length), [a_lat / k_max], rtol=1e-10, atol=1e-10)
    exact = math.sqrt(ode.y[0, -1])
    errors = []
    for ds in (1.0, 0.5, 0.25):
        s = np.arange(0.0, arc + length + ds / 2, ds)
        kappa = np.array([kappa_of(x) for x in s])
        v = mv.speed_profile(kappa, 80.0, a_lat, a, 8.0, ds=ds, start=math.sqrt(a_lat / k_max))
        errors.append(abs(v[-1] - exact) / exact)
        ax = np.diff(v * v) / (2 * ds)
        share = (ax / np.where(ax < 0, 8.0, a)) ** 2 + (v[:-1] ** 2 * kappa[:-1] / a_lat) ** 2
        assert share.max() <= 1 + 1e-9
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    print(f"\nspeed profile out of a clothoid: v {exact:.3f} m/s exact, errors {errors}, orders {orders}")
    assert errors[1] < 3e-3
    assert all(0.8 < p < 1.2 for p in orders)
