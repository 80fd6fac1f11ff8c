"""The ridden bike in a steady turn against the quasi-static balance of a
leaning motorcycle on toroidal tires.

About the line through the contact points, gravity and the centripetal
acceleration a of the centre of mass balance (Cossalter, Motorcycle
Dynamics, 2006, ch. 4): the contact lies t sin(phi) off the wheel plane (t
the crown radius, the load-weighted mean of the two tires along the
wheelbase), the centre of mass h - t from the crown centre along it. With
the wheels' gyroscopic moment (spin I w, w = v / r, precessing at the yaw
rate a / v, a couple sum(I / r) a cos(phi) that the lean must also carry):

    m g (h - t) sin(phi) = m a (t + (h - t) cos(phi)) + sum(I / r) a cos(phi)

Without the gyroscopic term this is the issue's formula, phi = phi_i +
asin(t sin(phi_i) / (h - t)), phi_i = atan(a / g). A rider hanging off,
the upper body leaned by theta into the turn on its hinge at the hip (at
z_hip; its centre of mass l above the hip), moves the centre of mass y_c =
m_u l sin(theta) / m to the inside of the wheel plane and to z_c = h - m_u
l (1 - cos(theta)) / m: about the contact line its lever arm becomes (z_c -
t) sin(phi) + y_c cos(phi) and its height t + (z_c - t) cos(phi) - y_c
sin(phi). The simulated lean is
compared with the balance at the measured centripetal acceleration of the
centre of mass (its speed times the yaw rate, averaged over the last 2.5 s
of a 14 s ride)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from tirelab.vehicle import Bike
from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle.rides import ride
from tirelab.vehicle.multibody import GRAVITY

CASES = [(20, 8), (40, 14), (80, 22), (150, 30)]


@pytest.fixture(scope="module")
def bike():
    return Bike.load("pre_moto3")


def balance(bike, a: float, gyroscopic: bool, body_lean: float = 0.0) -> float:
    """The lean (rad) that carries the centripetal acceleration `a` (m/s^2),
    the upper body leaned `body_lean` (rad) into the turn."""
    b = (bike.centre_of_mass[0] - bike.side_view.rear_axle[0]) / bike.wheelbase
    t = b * bike.tires["front"].spec.geometry.crown_radius + (1 - b) * bike.tires["rear"].spec.geometry.crown_radius
    h, m = bike.centre_of_mass[1], bike.mass
    u = bike.upper_body
    lever = u.com[1] - u.hip[1] if u is not None else 0.0
    mu = u.mass if u is not None else 0.0
    yc, zc = mu * lever * math.sin(body_lean) / m, h - mu * lever * (1 - math.cos(body_lean)) / m
    spin = sum(getattr(bike.spec.wheels, e).spin_inertia / bike.radii[e] for e in ("front", "rear")) if gyroscopic else 0
    return brentq(lambda p: GRAVITY * ((zc - t) * math.sin(p) + yc * math.cos(p))
                  - a * (t + (zc - t) * math.cos(p) - yc * math.sin(p)) - a * spin / m * math.cos(p), -0.5, 1.4)


def steady(bike, radius, speed, gains=None):
    """The lean (rad, into the turn), the centripetal acceleration of the
    centre of mass (m/s^2) and the upper body's lean into the turn (rad)."""
    r = ride(bike, mv.steady_turn(radius=f"{radius} m", speed=f"{speed} m/s", duration="14 s"), gains=gains)
    assert r.crashed is None
    v = r.vehicle
    t = v.index.to_numpy()
    com_speed = np.hypot(np.gradient(v["com_x"].to_numpy(), t), np.gradient(v["com_y"].to_numpy(), t))
    late = t > t[-1] - 2.5
    a = float(np.mean(com_speed[late] * v["yaw_rate"].to_numpy()[late]))
    return -float(v["roll"][late].mean()), a, -float(v["body_lean"][late].mean())


def test_the_issue_formula_is_the_balance_without_gyroscopic_moment(bike):
    b = (bike.centre_of_mass[0] - bike.side_view.rear_axle[0]) / bike.wheelbase
    t = b * bike.tires["front"].spec.geometry.crown_radius + (1 - b) * bike.tires["rear"].spec.geometry.crown_radius
    h = bike.centre_of_mass[1]
    for a in (2.0, 5.0, 7.0):
        phi_i = math.atan(a / GRAVITY)
        assert balance(bike, a, gyroscopic=False) == pytest.approx(phi_i + math.asin(t * math.sin(phi_i) / (h - t)),
                                                                   abs=1e-12)


@pytest.mark.parametrize("radius, speed", CASES, ids=[f"R{r}-v{v}" for r, v in CASES])
def test_the_steady_lean_is_the_balance(bike, radius, speed):
    """Within 0.5 deg with the wheels' gyroscopic moment (measured 0.13 to
    0.30 deg below it); the issue's formula, without it, is 0.2 to 0.65 deg
    below the simulated lean (docs/validation.md)."""
    phi, a, theta = steady(bike, radius, speed)
    assert a == pytest.approx(speed ** 2 / radius, rel=0.03)  # the rider holds the circle
    assert math.degrees(abs(phi - balance(bike, a, gyroscopic=True, body_lean=theta))) < 0.5


def test_hanging_off_leans_the_bike_less_by_what_the_balance_says(bike):
    """The rider leans the upper body into the turn by half the target
    roll: the bike's lean falls by what the balance gives for the upper
    body's measured lean, within 0.05 deg (measured: docs/validation.md);
    the lean itself within 0.5 deg, as above."""
    upright, a0, theta0 = steady(bike, 40, 14)
    hanging, a1, theta1 = steady(bike, 40, 14, gains={"body_lean": 0.5})
    assert math.degrees(theta1) > 10  # half of a 30 deg target, less what the muscles give
    expected = balance(bike, a0, True, theta0) - balance(bike, a1, True, theta1)
    print(f"lean: {math.degrees(upright):.3f} -> {math.degrees(hanging):.3f} deg (body {math.degrees(theta1):.2f} deg); "
          f"fall {math.degrees(upright - hanging):.3f} deg, balance {math.degrees(expected):.3f} deg")
    assert math.degrees(abs((upright - hanging) - expected)) < 0.05
    assert math.degrees(abs(hanging - balance(bike, a1, gyroscopic=True, body_lean=theta1))) < 0.5
