"""Energy of the ridden bike.

- A coast on the rigid rolling contact without damping anywhere keeps its
  mechanical energy (MuJoCo's kinetic and potential energy, the suspension
  springs included, plus the contact springs' 1/2 k delta^2).
- Ridden on the coupled tires, the mechanical energy changes by the work of
  every applied force and damper (booked in the core, `ride.work`, by the
  trapezoidal rule on each power), and the energy the tires' slip forces
  take from the bike is what their mechanics dissipate as sliding heat for
  the thermal models, within 1 % (the issue's bound)."""

import mujoco
import numpy as np
import pytest

from tirelab import contract as core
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
    for _ in range(15000):  # 3 s
        mujoco.mj_step1(m, d)
        deflections = mb.apply_road()
        energies.append(d.energy.sum() + sum(0.5 * k * max(x, 0.0) ** 2 for x in deflections))
        mujoco.mj_step2(m, d)
    e = np.array(energies)
    kinetic = 0.5 * bike.mass * v0 ** 2
    assert np.abs(e - e[0]).max() / kinetic < 2e-4, np.abs(e - e[0]).max() / kinetic
    assert d.qvel[0] == pytest.approx(v0, rel=1e-3)  # no rolling resistance: it coasts on


@pytest.fixture(scope="module", params=["tight", "wide"])
def slalom(request):
    return ride("pre_moto3", mv.slalom(line=request.param, cones=6))


def test_the_mechanical_energy_changes_by_the_work_of_the_forces(slalom):
    r = slalom
    assert r.crashed is None
    change = r.energy[1] - r.energy[0]
    moved = sum(abs(w) for w in r.work.values())
    assert abs(change - sum(r.work.values())) < 1e-4 * moved, (change, r.work)


def test_what_the_tires_slip_takes_is_the_sliding_heat_of_the_thermal_models(slalom):
    r = slalom
    for end in ("front", "rear"):
        taken = -r.work[f"tire_{end}_slip"]
        heat = r.dissipated[end]["sliding"]
        assert taken > 100 and heat == pytest.approx(taken, rel=0.01), (end, taken, heat)
