"""Energy of the ridden bike.

- A coast on the rigid rolling contact without damping anywhere keeps its
  mechanical energy (MuJoCo's kinetic and potential energy, the suspension
  springs included, plus the contact springs' 1/2 k delta^2).
- On the coupled tires, the mechanical energy changes by the work of every
  applied force (booked in the core by the trapezoidal rule on each force's
  power), and what the tires take from the bike is what their mechanics
  dissipate as sliding heat for the thermal models, within 1 % (the issue's
  bound), with the tires' vertical damping and rolling resistance switched
  off (they take energy that is not slip) and no aero or suspension damping
  (not booked in the ledger)."""

import math

import mujoco
import numpy as np
import pytest
import yaml

from tirelab import contract as core
from tirelab.magic_formula import MagicFormula
from tirelab.vehicle import Bike
from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle.multibody import Multibody
from tirelab.vehicle.rides import ride


def test_a_coast_without_slip_or_damping_keeps_its_energy():
    bike = Bike.load("pre_moto3").override({"suspension.front.damping": "0 N*s/m", "suspension.rear.damping": "0 N*s/m"})
    k = 2e5
    mb = Multibody(bike, contact=core.RigidRolling(stiffness=k, damping=0.0, creep=5e3), timestep=2e-4, energy=True)
    m, d = mb.model, mb.data
    d.qpos[2] = -0.004
    v0 = 12.0
    d.qvel[0] = v0
    for end in ("front", "rear"):
        d.qvel[mb.dof[f"{end}_spin"]] = v0 / (bike.radii[end] - 0.004)
    energies = []
    for i in range(15000):  # 3 s
        mujoco.mj_step1(m, d)
        deflections = mb.apply_road()
        energies.append(d.energy.sum() + sum(0.5 * k * max(x, 0.0) ** 2 for x in deflections))
        mujoco.mj_step2(m, d)
    e = np.array(energies)
    kinetic = 0.5 * bike.mass * v0 ** 2
    assert np.abs(e - e[0]).max() / kinetic < 2e-4, np.abs(e - e[0]).max() / kinetic
    assert d.qvel[0] == pytest.approx(v0, rel=1e-3)  # no rolling resistance: it coasts on


@pytest.fixture(scope="module")
def lossless(tmp_path_factory):
    """pre_moto3 on tires without vertical damping or rolling resistance, no aero, no suspension damping."""
    folder = tmp_path_factory.mktemp("lossless")
    for end, name in (("front", "front_120_70_ZR17"), ("rear", "rear_180_55_ZR17")):
        tir = MagicFormula.load(name).with_params(VERTICAL_DAMPING=0, QSY1=0, QSY3=0)
        tir.write(folder / f"{end}.tir")
        (folder / f"{end}.yaml").write_text(yaml.safe_dump({
            "base": name, "mechanics": {"source": "test: no vertical damping or rolling resistance",
                                        "magic_formula": str(folder / f"{end}.tir")}}))
    (folder / "bike.yaml").write_text(yaml.safe_dump({
        "base": "pre_moto3",
        "wheels": {"front": {"tire": str(folder / "front.yaml")}, "rear": {"tire": str(folder / "rear.yaml")}},
        "suspension": {"front": {"damping": "0 N*s/m"}, "rear": {"damping": "0 N*s/m"}},
        "aero": {"drag_area": "0 m^2"},
    }))
    return ride(Bike.load(folder / "bike.yaml"), mv.slalom(line="wide", cones=6))


def test_the_mechanical_energy_changes_by_the_work_of_the_forces(lossless):
    r = lossless
    assert r.crashed is None
    change = r.energy[1] - r.energy[0]
    total = sum(r.work.values())
    scale = sum(abs(w) for w in r.work.values())
    assert abs(change - total) < 0.01 * scale, (change, r.work)


def test_what_the_tires_take_is_the_sliding_heat_of_the_thermal_models(lossless):
    r = lossless
    taken = -(r.work["tire_front"] + r.work["tire_rear"])
    heat = r.dissipated["front"]["sliding"] + r.dissipated["rear"]["sliding"]
    assert taken > 0 and heat > 0
    assert heat == pytest.approx(taken, rel=0.01)
