"""The laser experiment's finite-volume model (Rust core, through
`tirelab.characterization`) against an independent solution of the same
problem (laser_reference.py: cosine series, thermal quadrupoles, Talbot
inversion): a three-layer laminate with an anisotropic belt, convection on
both faces, a Gaussian and a top-hat spot switched on and off, the outer
and inner faces at several pixels, on three grids (every cell and the step
divided by 1, 2 and 3). Prints the errors and the observed order; the
figures are in docs/validation.md. Run with `pytest -s` to see them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from laser_reference import Slab, solve, talbot
from tirelab.characterization.experiment import Experiment, Layer, graded

SLABS = [Slab(0.003, 0.30, 1.6e6), Slab(0.001, 0.40, 2.0e6, ratio_x=10.0, ratio_y=1.5), Slab(0.002, 0.20, 1.7e6)]
H_OUT, H_IN, T0 = 10.0, 5.0, 298.15
TIMES = np.arange(1.0, 30.0 + 1e-9, 1.5)
OUTER = np.array([[0, 0], [1.5e-3, 0], [0, 1.5e-3], [3e-3, 1e-3], [5e-3, 0], [0, 5e-3], [9e-3, 0]])
INNER = np.array([[0, 0], [3e-3, 0], [0, 3e-3], [6e-3, 0]])


def experiment(profile: str, radius: float) -> Experiment:
    raw = {"name": "reference", "source": "the verification case", "temperature": f"{T0} K",
           "laser": {"power": "0.6 W", "absorptivity": 1.0, "radius": f"{radius} m", "profile": profile,
                     "start": "2 s", "stop": "20 s"},
           "duration": "30 s",
           "faces": {"outer": {"convection": f"{H_OUT} W/(m^2*K)", "emissivity": 0.0},
                     "inner": {"convection": f"{H_IN} W/(m^2*K)", "emissivity": 0.0}},
           "cameras": {"outer": {"face": "outer", "file": "unused.csv"}, "inner": {"face": "inner", "file": "unused.csv"}},
           "grid": {"half_width": "20 mm", "fine_radius": "10 mm"}}
    return Experiment.from_dict(raw, "reference")


def model(e: Experiment) -> tuple[np.ndarray, np.ndarray]:
    layers = [Layer(f"slab{i}", f"m{i}", s.thickness, 1, s.conductivity, s.heat_capacity, (s.ratio_y, s.ratio_x))
              for i, s in enumerate(SLABS)]
    out = e.run(graded(layers, e.spec.grid), cameras={"outer": (np.r_[0.0, TIMES], OUTER),
                                                      "inner": (np.r_[0.0, TIMES], INNER)})
    return out["outer"][1:] - T0, out["inner"][1:] - T0


def test_the_reference_inverts_and_solves_a_known_case():
    """Its inverter on F = s^-3/2 (2 sqrt(t / pi)), and its solution for a
    Gaussian spot on a thick slab against the half-space centre rise
    P / (pi^(3/2) k a) atan(2 sqrt(kappa t) / a)."""
    t = np.array([0.1, 1.0, 10.0])
    assert np.max(np.abs(talbot(lambda s: s**-1.5, t) - 2 * np.sqrt(t / math.pi))) < 1e-11
    k, rc, w, p = 0.25, 2e6, 0.002, 1.8
    t = np.arange(1.0, 6.0)
    o, _ = solve([Slab(0.02, k, rc)], "gaussian", p, w, 0.012, 0.0, 0.0, 0.0, 1e9, t, [[0, 0]], [[0, 0]], modes=80)
    a = w / math.sqrt(2)
    exact = p / (math.pi**1.5 * k * a) * np.arctan(2 * np.sqrt(k / rc * t) / a)
    assert np.max(np.abs(o[:, 0] / exact - 1)) < 1e-10


@pytest.mark.parametrize("profile, radius, modes, factors", [("gaussian", 2.5e-3, 60, (1, 2, 3)),
                                                             ("top_hat", 2.0e-3, 150, (1, 2))])
def test_the_laser_experiment_converges_to_the_reference_at_second_order(profile, radius, modes, factors):
    """The top-hat's series converges slowly (its transform falls as
    rho^-3/2): with 150 modes the reference is good to about 4e-4 of the
    rise, enough for the grids 1 and 1/2 only."""
    e = experiment(profile, radius)
    g = e.spec.grid
    ref_o, ref_i = solve(SLABS, profile, 0.6, radius, g.half_width, H_OUT, H_IN, 2.0, 20.0, TIMES, OUTER, INNER,
                         modes=modes)
    scale_o, scale_i = np.abs(ref_o).max(), np.abs(ref_i).max()
    errors = []
    for factor in factors:
        o, i = model(e.refined(factor) if factor > 1 else e)
        errors.append((np.abs(o - ref_o).max() / scale_o, np.abs(i - ref_i).max() / scale_i,
                       np.sqrt(np.mean((o - ref_o) ** 2)) / scale_o))
    orders = [math.log(a[2] / b[2]) / math.log(fb / fa) for a, b, fa, fb in zip(errors, errors[1:], factors, factors[1:])]
    print(f"\n{profile}: outer rise {scale_o:.2f} K, inner {scale_i:.3f} K; max error outer / inner, rms outer "
          f"(share of the rise), grids " + ", ".join(f"1/{f}" for f in factors) + ": "
          + "; ".join(f"{a:.2e} / {b:.2e}, {c:.2e}" for a, b, c in errors)
          + "; observed order (rms) " + ", ".join(f"{o:.2f}" for o in orders))
    # measured: the default grid within 0.21 % (Gaussian) and 1.0 % (top-hat, at the disc's edge) of the outer
    # rise, 3.4 and 3.5 % of the inner (0.09 K); the finer grids converging at second order
    assert errors[0][0] < 0.015 and errors[0][1] < 0.05, errors
    assert all(o > 1.6 for o in orders), orders
