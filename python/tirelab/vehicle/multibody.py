"""The bike's multibody model on MuJoCo, generated from its data (no XML
file to keep in step with the YAML).

The tree: the rear frame, free in space (the rider welded to it, but for
the upper body on a hinge at the hip, about the frame's forward axis, its
spring and damper the trunk's muscles); on it the
swingarm, a hinge at the pivot with the rear spring and damper through the
linkage, carrying the rear wheel; the steering, a hinge on the steering
axis, carrying the fork lowers on a slide along that axis (the front spring
and damper), which carry the front wheel. A benchmark bike has neither
swingarm nor slide: its wheels hang on the rear frame and the steering.
Every body's frame is parallel to the world's at the reference position,
with its origin at its joint. MuJoCo's own contacts are off: the road acts
through the wheels' contact model in the core (`_core.Wheels`), one call
per step for both wheels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .. import contract as core
from .bike import Bike, Placed

#: The road's gravity, m/s^2 (Meijaard et al. 2007 use 9.81).
GRAVITY = 9.81


def _vec(v) -> str:
    return " ".join(f"{x:.17g}" for x in v)


def _inertial(p: Placed, origin: np.ndarray) -> str:
    i = p.inertia
    full = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]
    return f'<inertial pos="{_vec(p.com - origin)}" mass="{p.mass:.17g}" fullinertia="{_vec(full)}"/>'


@dataclass(frozen=True)
class Springs:
    """The suspension as MuJoCo joint springs: stiffness, spring reference
    (the joint position of zero spring force), damping and range, for the
    fork slide (m, compression positive) and the swingarm hinge (rad, the
    rear axle rising positive)."""

    fork: tuple[float, float, float, tuple[float, float]]
    swingarm: tuple[float, float, float, tuple[float, float]]


def springs(bike: Bike) -> Springs:
    """At the reference stroke each joint is at 0. The fork's spring pushes
    `preload + rate * stroke` along the axis. The rear shock's rate,
    preload and damping reach the wheel divided by the linkage ratio (its
    square for rate and damping), and the swingarm's hinge sees them times
    the arm's horizontal length (squared): a constant ratio and small
    swingarm angles."""
    f, r = bike.spec.suspension.front, bike.spec.suspension.rear
    fork = (f.rate, -(f.preload / f.rate + f.reference_stroke), f.damping,
            (-f.reference_stroke, f.travel - f.reference_stroke))
    arm = float(bike.side_view.pivot[0] - bike.side_view.rear_axle[0])
    wheel_rate, wheel_preload = r.rate / r.linkage_ratio ** 2, r.preload / r.linkage_ratio
    k = wheel_rate * arm ** 2
    ref = r.reference_stroke / arm
    swingarm = (k, -(wheel_preload * arm / k + ref), r.damping / r.linkage_ratio ** 2 * arm ** 2,
                (-ref, (r.travel - r.reference_stroke) / arm))
    return Springs(fork=fork, swingarm=swingarm)


def _spring(name: str, kind: str, axis, spring) -> str:
    stiffness, ref, damping, (low, high) = spring
    return (f'<joint name="{name}" type="{kind}" axis="{_vec(axis)}" stiffness="{stiffness:.17g}" '
            f'springref="{ref:.17g}" damping="{damping:.17g}" range="{low:.17g} {high:.17g}"/>')


def mjcf(bike: Bike, *, timestep: float, integrator: str = "Euler", energy: bool = False) -> str:
    """The MJCF text of the bike's model (`energy`: MuJoCo computes the
    kinetic and potential energy, springs included, in `data.energy`)."""
    sv, bodies = bike.side_view, bike.bodies()
    full = bike.spec.model == "full"
    up = np.array([sv.steering_axis[0], 0.0, sv.steering_axis[1]])
    pivot, h = np.array([0.0, 0.0, sv.pivot[1]]), np.array([sv.steering_axis_point[0], 0.0, sv.steering_axis_point[1]])
    rear_axle = np.array([sv.rear_axle[0], 0.0, sv.rear_axle[1]])
    front_axle = np.array([sv.front_axle[0], 0.0, sv.front_axle[1]])
    s = springs(bike) if full else None

    def wheel(end: str, origin: np.ndarray, parent: np.ndarray) -> str:
        return (f'<body name="{end}_wheel" pos="{_vec(origin - parent)}">'
                f'<joint name="{end}_spin" type="hinge" axis="0 1 0"/>{_inertial(bodies[f"{end}_wheel"], origin)}</body>')

    lock = f' range="{-bike.spec.geometry.steering_lock:.17g} {bike.spec.geometry.steering_lock:.17g}"' if full else ""
    rider = (f'<body name="rider">{_inertial(bodies["rider"], np.zeros(3))}</body>' if "rider" in bodies else "")
    if (u := bike.upper_body) is not None:
        hip = np.array([u.hip[0], 0.0, u.hip[1]])
        rider += (f'<body name="rider_upper_body" pos="{_vec(hip)}"><joint name="body_lean" type="hinge" axis="1 0 0" '
                  f'stiffness="{u.stiffness:.17g}" damping="{u.damping:.17g}"/>'
                  f'{_inertial(bodies["rider_upper_body"], hip)}</body>')
    if full:
        rear = (f'<body name="swingarm" pos="{_vec(pivot)}">{_spring("swingarm", "hinge", [0, 1, 0], s.swingarm)}'
                f'{_inertial(bodies["swingarm"], pivot)}{wheel("rear", rear_axle, pivot)}</body>')
        front = (f'<body name="fork_lowers" pos="{_vec(front_axle - h)}">{_spring("fork", "slide", up, s.fork)}'
                 f'{_inertial(bodies["fork_lowers"], front_axle)}{wheel("front", front_axle, front_axle)}</body>')
    else:
        rear, front = wheel("rear", rear_axle, np.zeros(3)), wheel("front", front_axle, h)
    return f"""<mujoco model="{bike.name}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep:.17g}" integrator="{integrator}" gravity="0 0 {-GRAVITY}"><flag contact="disable"{' energy="enable"' if energy else ''}/></option>
  <worldbody>
    <body name="rear_frame"><freejoint name="root"/>{_inertial(bodies["rear_frame"], np.zeros(3))}{rider}{rear}
      <body name="steering" pos="{_vec(h)}"><joint name="steer" type="hinge" axis="{_vec(up)}"{lock}/>
        {_inertial(bodies["steering"], h)}{front}</body>
    </body>
  </worldbody>
</mujoco>"""


def wheels_config(bike: Bike, model, contact: core.RigidRolling) -> core.WheelsConfig:
    """What the core's wheels read: each wheel's body and spin degree of
    freedom in `model` (a MuJoCo model of `bike`) and its section."""
    def wheel(end: str) -> core.WheelConfig:
        tire = bike.tires[end]
        return core.WheelConfig(body=model.body(f"{end}_wheel").id,
                                spin_dof=int(model.jnt_dofadr[model.joint(f"{end}_spin").id]),
                                unloaded_radius=bike.radii[end],
                                crown_radius=tire.spec.geometry.crown_radius if tire is not None else 0.0)

    return core.WheelsConfig(front=wheel("front"), rear=wheel("rear"), rigid_rolling=contact)


class Multibody:
    """A bike's MuJoCo model and data; with `contact`, the road acts on its
    wheels through the rigid rolling law (`apply_road`; a ride puts tires
    there instead, `rides.py`). Degrees of freedom
    by name in `dof` (the free joint's are x, y, z, roll, pitch, yaw: linear
    velocity in the world frame, angular in the rear frame's)."""

    def __init__(self, bike: Bike, *, contact: core.RigidRolling | None = None, timestep: float = 1e-3,
                 integrator: str = "Euler", energy: bool = False):
        import mujoco

        self.mujoco = mujoco
        self.bike = bike
        self.model = mujoco.MjModel.from_xml_string(mjcf(bike, timestep=timestep, integrator=integrator, energy=energy))
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.dof = dict(zip(("x", "y", "z", "roll", "pitch", "yaw"), range(6)))
        self.qpos = {}
        for j in range(1, m.njnt):
            self.dof[m.joint(j).name] = int(m.jnt_dofadr[j])
            self.qpos[m.joint(j).name] = int(m.jnt_qposadr[j])
        self.wheels = _core.Wheels(wheels_config(bike, m, contact).to_json()) if contact is not None else None

    def apply_road(self) -> tuple[float, float]:
        """The road's forces on the wheels into `xfrc_applied`, from the
        positions and velocities MuJoCo has computed; each wheel's deflection."""
        d = self.data
        return self.wheels.apply(d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.qvel, d.xfrc_applied)

    def accelerations(self, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """qacc at the state (qpos, qvel), the road's forces included."""
        mj, m, d = self.mujoco, self.model, self.data
        d.qpos[:], d.qvel[:] = qpos, qvel
        mj.mj_fwdPosition(m, d)
        mj.mj_fwdVelocity(m, d)
        self.apply_road()
        mj.mj_forward(m, d)
        return d.qacc.copy()

    def step(self):
        """One step of the integrator, the road's forces held over it."""
        mj, m, d = self.mujoco, self.model, self.data
        mj.mj_step1(m, d)
        self.apply_road()
        mj.mj_step2(m, d)

    def perturbed(self, qpos: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """qpos moved by the tangent vector dq (nv), through the free joint's quaternion."""
        out = qpos.copy()
        self.mujoco.mj_integratePos(self.model, out, dq, 1.0)
        return out

