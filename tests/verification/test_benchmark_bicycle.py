"""The multibody model against the benchmark bicycle of Meijaard et al.
(2007), "Linearized dynamics equations for the balance and steer of a
bicycle: a benchmark and review", Proc. R. Soc. A 463:1955: its Table 1
parameters (tests/data/meijaard2007/parameters.csv) as the shipped bike
`meijaard_benchmark`, its Table 2 eigenvalues and its weave and capsize
speeds (eigenvalues.csv, speeds.csv; both from the paper)."""

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from tirelab import contract as core
from tirelab.vehicle import Bike, eigenvalues
from tirelab.vehicle.multibody import Multibody

DATA = Path(__file__).parent.parent / "data" / "meijaard2007"
TABLE1 = {row.split(",")[0]: float(row.split(",")[1]) for row in (DATA / "parameters.csv").read_text().splitlines()[1:]}
TABLE2 = np.loadtxt(DATA / "eigenvalues.csv", delimiter=",", skiprows=1)
SPEEDS = {row.split(",")[0]: float(row.split(",")[1]) for row in (DATA / "speeds.csv").read_text().splitlines()[1:]}


@pytest.fixture(scope="module")
def bike():
    return Bike.load("meijaard_benchmark")


def reference(row) -> np.ndarray:
    v, re1, re2, im, capsize, castering = row
    return np.array([complex(re1, im), complex(re2, -im), capsize, castering])


def error(lam: np.ndarray, ref: np.ndarray) -> float:
    """The largest distance from a reference eigenvalue to the nearest of `lam`."""
    assert len(lam) == len(ref)
    return max(np.min(np.abs(lam - r)) for r in ref)


def test_the_shipped_bike_is_table_1(bike):
    """Wheelbase and trail, derived from the steering axis and the fork
    offset, and every body placed in the paper's axes (z down there)."""
    assert bike.wheelbase == pytest.approx(TABLE1["w"], abs=1e-12)
    assert bike.trail == pytest.approx(TABLE1["c"], abs=1e-12)
    b = bike.bodies()
    for name, key in (("rear_frame", "B"), ("steering", "H")):
        assert b[name].mass == TABLE1[f"m{key}"]
        assert b[name].com[[0, 2]] == pytest.approx([TABLE1[f"x{key}"], -TABLE1[f"z{key}"]], abs=1e-12)
        t = b[name].inertia
        assert [t[0, 0], t[1, 1], t[2, 2], -t[0, 2]] == pytest.approx(
            [TABLE1[f"I{key}{a}"] for a in ("xx", "yy", "zz", "xz")], abs=1e-14)
    for name, key in (("rear_wheel", "R"), ("front_wheel", "F")):
        assert b[name].mass == TABLE1[f"m{key}"]
        assert b[name].com[2] == TABLE1[f"r{key}"]
        assert np.diag(b[name].inertia) == pytest.approx([TABLE1[f"I{key}xx"], TABLE1[f"I{key}yy"], TABLE1[f"I{key}xx"]])


def test_the_mujoco_model_carries_the_bodies(bike):
    mb = Multibody(bike, contact=core.RigidRolling(stiffness=1e6, damping=0.0, creep=1e6))
    assert mb.model.nv == 9  # free rear frame, two spins, steer
    assert mb.model.body_subtreemass[1] == pytest.approx(94.0, abs=1e-12)
    mb.accelerations(mb.model.qpos0, np.zeros(mb.model.nv))
    com = mb.data.subtree_com[1]
    assert com == pytest.approx([*bike.centre_of_mass[:1], 0.0, bike.centre_of_mass[1]], abs=1e-12)


@pytest.mark.parametrize("row", TABLE2, ids=[f"{v:g} m/s" for v in TABLE2[:, 0]])
def test_eigenvalues_match_table_2(bike, row):
    """Within 1e-3 1/s (the issue's bound); measured at most 5.0e-5, the
    stiff contact's own error (next test)."""
    assert error(eigenvalues(bike, row[0]), reference(row)) < 1e-4


def test_the_stiff_contact_converges_to_rolling_without_slip(bike):
    """The error at 10 m/s falls tenfold per tenfold creep damping: first
    order in 1/creep, towards the constraint of the paper."""
    row = TABLE2[-1]
    errors = [error(eigenvalues(bike, row[0], contact=core.RigidRolling(stiffness=1e9, damping=0.0, creep=c)),
                    reference(row)) for c in (1e6, 1e7)]
    order = np.log10(errors[0] / errors[1])
    assert 0.9 < order < 1.1, errors


def test_weave_and_capsize_speeds(bike):
    """Where the weave's real part and the capsize root cross zero: within
    0.01 m/s of the paper (measured to 1e-5 m/s)."""
    def weave(v):
        lam = eigenvalues(bike, v)
        return lam[np.abs(lam.imag) > 0].real.max()

    def capsize(v):
        lam = eigenvalues(bike, v)
        return lam[lam.imag == 0].real.max()

    assert brentq(weave, 4.0, 4.6, xtol=1e-6) == pytest.approx(SPEEDS["weave"], abs=1e-3)
    assert brentq(capsize, 5.8, 6.3, xtol=1e-6) == pytest.approx(SPEEDS["capsize"], abs=1e-3)

