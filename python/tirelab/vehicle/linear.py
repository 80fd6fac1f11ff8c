"""The straight-running motion of a bike, linearized: its eigenvalues.

At a forward speed the bike runs upright and straight, each wheel spinning
so that it rolls without sliding (found by Newton's method on the in-plane
accelerations: height, pitch, spins). The dynamics are differentiated there
by central differences in MuJoCo's tangent space (positions moved through
the free joint's quaternion); the lateral motion (sideways velocity, roll,
yaw, steer and their rates) decouples from the in-plane motion by symmetry.
The sideways velocity is taken relative to the heading, so that the yaw
angle and the sideways position drop out (neither changes any force), and
what is left is the lateral block: roll, steer, sideways velocity, roll
rate, yaw rate, steer rate.

A benchmark bike rolls on the rigid rolling contact (`BENCHMARK_CONTACT`):
its contact modes, which the constraint of Meijaard et al. (2007) does not
have, are faster than `CONTACT_MODE_RATE` and left out; the rest converge
to the constrained bike's eigenvalues as 1/stiffness and 1/creep
(docs/validation.md).
"""

from __future__ import annotations

import numpy as np

from .. import contract as core
from ..errors import ParameterError
from ..units import si
from .bike import Bike
from .multibody import Multibody

#: The knife-edge wheels' contact for the benchmark: stiff enough that the
#: benchmark eigenvalues are within 5e-5 1/s of the constrained ones (the
#: errors fall as 1/stiffness and 1/creep; a stiffer creep lets the round-off
#: of the sliding velocity, about 1e-15 V, into the differences).
BENCHMARK_CONTACT = core.RigidRolling(stiffness=1e9, damping=0.0, creep=1e8)
#: Eigenvalues faster than this (1/s) belong to the stiff contact.
CONTACT_MODE_RATE = 1e4
#: Central-difference steps: positions (m, rad; well inside the static
#: deflection of the stiff contact, about 3e-7 m, so that no wheel lifts off)
#: and velocities (m/s, rad/s; the forces are linear in them and the
#: inertial terms quadratic, which central differences take exactly, so a
#: large step keeps the round-off of the creep forces out).
POSITION_STEP = 1e-7
VELOCITY_STEP = 1e-4


def straight_running(mb: Multibody, speed: float, stiffness: float) -> tuple[np.ndarray, np.ndarray]:
    """qpos and qvel of upright, straight running at `speed` (m/s): the
    height, pitch and wheel spins where those accelerations vanish."""
    dof = mb.dof
    qpos = mb.model.qpos0.copy()
    qvel = np.zeros(mb.model.nv)
    qvel[dof["x"]] = speed
    for end in ("front", "rear"):
        qvel[dof[f"{end}_spin"]] = speed / mb.bike.radii[end]
    # Pressed into the road (a stiff contact has no slope above it).
    qpos[2] = -mb.bike.mass * 9.81 / stiffness
    positions, spins = [dof["z"], dof["pitch"]], [dof["front_spin"], dof["rear_spin"]]
    rows = positions + spins

    def state(x):
        dq = np.zeros(mb.model.nv)
        dq[positions] = x[:2]
        v = qvel.copy()
        v[spins] += x[2:]
        return mb.perturbed(qpos, dq), v

    for _ in range(40):
        a = mb.accelerations(qpos, qvel)[rows]
        jac = np.empty((4, 4))
        for k in range(4):
            x = np.zeros(4)
            x[k] = 1e-8
            jac[:, k] = (mb.accelerations(*state(x))[rows] - a) / 1e-8
        x = np.linalg.solve(jac, -a)
        qpos, qvel = state(x)
        if np.max(np.abs(x)) < 1e-13:
            break
    return qpos, qvel


def state_matrix(mb: Multibody, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """d(dq, qvel)/dt against (dq, qvel) at the state, 2 nv x 2 nv, where the
    rear frame does not turn (its angular velocity is zero, so the
    tangent-space position rates are the velocities)."""
    nv = mb.model.nv
    a = np.zeros((2 * nv, 2 * nv))
    a[:nv, nv:] = np.eye(nv)
    for i in range(nv):
        dq = np.zeros(nv)
        dq[i] = POSITION_STEP
        a[nv:, i] = (mb.accelerations(mb.perturbed(qpos, dq), qvel)
                     - mb.accelerations(mb.perturbed(qpos, -dq), qvel)) / (2 * POSITION_STEP)
        dv = np.zeros(nv)
        dv[i] = VELOCITY_STEP
        a[nv:, nv + i] = (mb.accelerations(qpos, qvel + dv) - mb.accelerations(qpos, qvel - dv)) / (2 * VELOCITY_STEP)
    return a


def lateral_block(mb: Multibody, a: np.ndarray, speed: float) -> np.ndarray:
    """The lateral motion's state matrix, in (roll, steer, heading-relative
    sideways velocity, roll rate, yaw rate, steer rate)."""
    nv, dof = mb.model.nv, mb.dof
    t = np.eye(2 * nv)
    t[nv + dof["y"], dof["yaw"]] = -speed  # v_y' = v_y - V psi
    a = t @ a @ np.linalg.inv(t)
    keep = [dof["roll"], dof["steer"], nv + dof["y"], nv + dof["roll"], nv + dof["yaw"], nv + dof["steer"]]
    return a[np.ix_(keep, keep)]


def eigenvalues(bike: Bike | str, speed, *, contact: core.RigidRolling = BENCHMARK_CONTACT) -> np.ndarray:
    """Eigenvalues (1/s, complex, sorted by real part then imaginary part)
    of the lateral motion linearized about straight running at `speed`;
    a benchmark bike's wheels roll on `contact`.

    >>> eigenvalues("meijaard_benchmark", "5 m/s")  # weave pair, capsize, castering
    """
    bike = Bike.load(bike) if isinstance(bike, str) else bike
    v = si(speed, "m/s", "speed")
    if not (v >= 0 and np.isfinite(v)):
        raise ParameterError(f"speed = {speed}: must be a finite speed, 0 or more")
    if bike.spec.model != "benchmark":
        raise ParameterError(f"eigenvalues: {bike.name} rolls on tires, whose states the linearization does not "
                             "take yet; only benchmark bikes (rigid rolling) are linearized")
    mb = Multibody(bike, contact=contact)
    qpos, qvel = straight_running(mb, v, contact.stiffness)
    lam = np.linalg.eigvals(lateral_block(mb, state_matrix(mb, qpos, qvel), v))
    lam = lam[np.abs(lam) < CONTACT_MODE_RATE]
    return lam[np.lexsort((lam.imag, lam.real))]
