"""Motorcycles as data: YAML files validated on load (pydantic), every number
with a unit and every section with its source, `base:` inheritance for setup
variants (a variant names its base and changes a key or two).

The bike's side view is given at its *reference position*: upright, both
wheels on a flat road, each suspension at its `reference_stroke`. Frame
points are `[x, z]` (x forward, z up, y to the left by symmetry) from the
ground point below the swingarm pivot, so that they belong to the frame: a
longer swingarm moves the rear wheel back, a more raked fork turns the
steering axis about `steering_axis_point` (the front axle staying at its
radius above the road: the fork's length follows, `Bike.fork_length`), and the
frame stays where it is. Trail and
wheelbase follow from the geometry (`Bike.trail`, `Bike.wheelbase`) and are
never entered. A rigid bike (the benchmark) has a swingarm of length 0: its
rear axle is the pivot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from ..errors import ParameterError
from ..params import (Angle, Area, Distance, ForceValue, Length, LinearDamping, LinearRate, Mass, MomentOfInertia,
                      NonNegativeLength, ParameterSet, Point, Source, Spec, Torque, si_field)
from ..tire import Tire



#: The highest centre of mass of any part a bike file may place, m (a rider's
#: head on a touring bike is about 1.6 m up).
MAX_COM_HEIGHT = 2.0


class Inertia(Spec):
    """About the body's centre of mass, in the bike's axes (x forward, y
    left, z up): the tensor's entries, `xz` the off-diagonal one (for a body
    whose mass lies forward-and-up along a line, xz < 0)."""

    xx: MomentOfInertia
    yy: MomentOfInertia
    zz: MomentOfInertia
    xz: MomentOfInertia = 0.0

    @model_validator(mode="after")
    def _physical(self):
        """A rigid body's principal moments are positive and each is at most
        the sum of the other two."""
        moments = np.linalg.eigvalsh(self.tensor())
        if moments[0] <= 0:
            raise ValueError(f"the tensor is not positive definite (principal moments {_moments(moments)} kg*m^2)")
        if moments[2] > moments[0] + moments[1] + 1e-12 * moments[2]:
            raise ValueError(f"no rigid body has these principal moments ({_moments(moments)} kg*m^2: the largest "
                             "exceeds the sum of the other two)")
        return self

    def tensor(self) -> np.ndarray:
        return np.array([[self.xx, 0.0, self.xz], [0.0, self.yy, 0.0], [self.xz, 0.0, self.zz]])


def _moments(m) -> str:
    return ", ".join(f"{x:.4g}" for x in m)


class Body(Spec):
    source: Source
    mass: Mass
    com: Point
    inertia: Inertia


class KnifeEdge(Spec):
    """A rigid wheel of zero width, for the benchmark."""

    radius: Length


class Wheel(Spec):
    """A wheel: its tire (a shipped tire name or a YAML path; full bikes), or
    a knife edge (benchmark), and its mass; the centre of mass is the axle."""

    source: Source
    tire: str | None = None
    knife_edge: KnifeEdge | None = None
    mass: Mass
    spin_inertia: Annotated[float, si_field("kg*m^2"), Field(gt=0)]
    diametral_inertia: Annotated[float, si_field("kg*m^2"), Field(gt=0)]

    @model_validator(mode="after")
    def _one(self):
        if (self.tire is None) == (self.knife_edge is None):
            raise ValueError("give either tire (its name or YAML file) or knife_edge (radius)")
        if 2 * self.diametral_inertia < self.spin_inertia * (1 - 1e-12):
            raise ValueError("spin_inertia exceeds twice diametral_inertia, which no wheel has")
        return self


class Wheels(Spec):
    front: Wheel
    rear: Wheel


class ChassisGeometry(Spec):
    source: Source
    caster_angle: Angle = Field(description="steering axis from the vertical")
    fork_offset: Distance = Field(description="front axle ahead of the steering axis, perpendicular to it")
    steering_axis_point: Point
    swingarm_length: NonNegativeLength
    pivot_height: Length
    minimum_trail: Distance = 0.0
    #: The handlebars turn at most this far each way (full bikes), rad.
    steering_lock: Angle = Field(default=math.radians(35), gt=0, lt=math.radians(80))

    @field_validator("caster_angle")
    @classmethod
    def _caster(cls, v: float) -> float:
        if not 0 < v < math.radians(45):
            raise ValueError(f"{math.degrees(v):.1f} deg: a steering axis between 0 and 45 deg from the vertical")
        return v


class Bodies(Spec):
    """The rigid bodies besides the wheels and the rider, each in its own
    axes, so that a change of geometry carries it along:

    - `rear_frame` (frame, engine, tank; the rider too, in the benchmark):
      frame points, from the ground below the pivot;
    - `steering` (handlebars, triple clamps, fork tubes) in the steering
      axes: origin `steering_axis_point`, z up the steering axis, x
      perpendicular to it, forward;
    - `fork_lowers` (sliders, axle, front calipers: unsprung) in the same
      axes from the front axle;
    - `swingarm` in its axes: origin the pivot, x along the swingarm
      forward (from the rear axle to the pivot, so a centre of mass behind
      the pivot has x < 0), z perpendicular to it, up."""

    rear_frame: Body
    steering: Body
    swingarm: Body | None = None
    fork_lowers: Body | None = None


class FrontSuspension(Spec):
    source: Source
    rate: LinearRate
    preload: ForceValue
    damping: LinearDamping
    travel: Length
    reference_stroke: NonNegativeLength


class RearSuspension(Spec):
    """At the shock, with a constant linkage ratio (wheel travel over shock
    travel); the wheel sees rate / ratio^2 and damping / ratio^2."""

    source: Source
    rate: LinearRate
    preload: ForceValue
    damping: LinearDamping
    linkage_ratio: float = Field(gt=0.5, lt=5)
    travel: Length = Field(description="of the wheel")
    reference_stroke: NonNegativeLength = Field(description="of the wheel")


class Suspension(Spec):
    front: FrontSuspension
    rear: RearSuspension


class RiderGains(Spec):
    """The virtual rider's gains (docs/physics.md, section 18); the defaults
    ride every shipped bike in steady turns and lane changes at 5 and 40 m/s
    (tests/test_ride.py), and the Pre-Moto3 on every shipped maneuver."""

    preview: Annotated[float, si_field("s"), Field(gt=0)] = 1.0
    min_preview_distance: Length = 4.0
    roll: Annotated[float, si_field("N*m/rad"), Field(ge=0)] = 150.0
    roll_rate: Annotated[float, si_field("N*m*s/rad"), Field(ge=0)] = 30.0
    steer_rate: Annotated[float, si_field("N*m*s/rad"), Field(ge=0)] = 6.0
    speed: Annotated[float, si_field("N*m*s/m"), Field(ge=0)] = 120.0
    speed_integral: Annotated[float, si_field("N*m/m"), Field(ge=0)] = 30.0
    speed_preview: Annotated[float, si_field("s"), Field(ge=0)] = 0.5
    max_lean: Angle = Field(default=math.radians(55), gt=0, lt=math.radians(70))
    #: The upper body's lean into the turn relative to the frame, per
    #: target roll (0: in line with the bike; hanging off, 0.3 or so), and its largest.
    body_lean: float = Field(default=0.0, ge=0, le=1)
    max_body_lean: Angle = Field(default=math.radians(30), ge=0, lt=math.radians(60))
    #: The pace with the tires' grip: the plan's speed times the lower grip
    #: factor of the two tires to this power (0: the plan whatever the grip;
    #: 0.5: the speed of a grip-limited bend, v^2 ~ mu).
    grip_pace: float = Field(default=0.0, ge=0, le=1)


class UpperBody(Spec):
    """The part of the rider that leans (trunk, head, arms): on a hinge
    at the hip, about the frame's forward axis, held by the rider at the
    lean asked for (`RiderGains.body_lean`) with the stiffness and damping of
    the trunk's muscles. Its mass, centre of mass and inertia are part of
    the rider's: the rest stays welded to the frame."""

    mass: Mass
    com: Point
    inertia: Inertia
    hip: Point
    stiffness: Annotated[float, si_field("N*m/rad"), Field(gt=0)]
    damping: Annotated[float, si_field("N*m*s/rad"), Field(ge=0)]


class Rider(Spec):
    """The whole rider's body (mass, centre of mass, inertia), welded to
    the rear frame but for its `upper_body`, if given; how the rider rides
    (`gains`)."""

    source: Source
    mass: Mass
    com: Point
    inertia: Inertia
    upper_body: UpperBody | None = None
    gains: RiderGains = RiderGains()


class Drive(Spec):
    """Chain drive: the chain runs from the gearbox sprocket (its centre a
    frame point) to the rear sprocket (on the rear axle); its pull acts along
    that line, so it loads the swingarm as on the real bike."""

    source: Source
    gearbox_sprocket_centre: Point
    gearbox_sprocket_radius: Length
    rear_sprocket_radius: Length
    max_wheel_torque: Torque


class Brakes(Spec):
    source: Source
    front_share: float = Field(ge=0, le=1)
    max_wheel_torque: Torque


class Aero(Spec):
    source: Source
    drag_area: Area = Field(description="CdA")
    lift_area: Annotated[float, si_field("m^2")] = Field(default=0.0, description="ClA, positive up")
    centre_of_pressure: Point


class BikeSpec(Spec):
    name: str
    description: str
    model: Literal["full", "benchmark"] = "full"
    geometry: ChassisGeometry
    wheels: Wheels
    bodies: Bodies
    suspension: Suspension | None = None
    rider: Rider | None = None
    drive: Drive | None = None
    brakes: Brakes | None = None
    aero: Aero | None = None

    @model_validator(mode="after")
    def _model(self):
        if self.model == "benchmark":
            extra = [k for k in ("suspension", "rider", "drive", "brakes", "aero") if getattr(self, k) is not None]
            extra += [f"bodies.{k}" for k in ("swingarm", "fork_lowers") if getattr(self.bodies, k) is not None]
            if extra:
                raise ValueError(f"a benchmark bike is rigid, with the rider in the rear frame: remove {extra[0]}")
            if self.geometry.swingarm_length != 0:
                raise ValueError("a benchmark bike is rigid: geometry.swingarm_length must be 0 m (the rear axle at "
                                 "the pivot)")
            for end in ("front", "rear"):
                if getattr(self.wheels, end).knife_edge is None:
                    raise ValueError(f"a benchmark bike has knife-edge wheels: wheels.{end} needs knife_edge")
        else:
            missing = [k for k in ("suspension", "drive", "brakes", "aero") if getattr(self, k) is None]
            missing += [f"bodies.{k}" for k in ("swingarm", "fork_lowers") if getattr(self.bodies, k) is None]
            if missing:
                raise ValueError(f"a full bike needs {missing[0]}")
            for end in ("front", "rear"):
                if getattr(self.wheels, end).tire is None:
                    raise ValueError(f"a full bike rolls on tires: wheels.{end} needs tire")
            if self.geometry.swingarm_length == 0:
                raise ValueError("a full bike has a swingarm: geometry.swingarm_length must be positive")
        return self


@dataclass(frozen=True)
class Placed:
    """A rigid body at the reference position: mass (kg), centre of mass
    (3, m) and the inertia tensor about it (3 x 3, kg m^2), in the bike's
    axes (x forward, y left, z up, from the ground below the pivot)."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray


def _about_origin(p: Placed) -> np.ndarray:
    """The inertia tensor of `p` about the origin (parallel axes)."""
    return p.inertia + p.mass * (p.com @ p.com * np.eye(3) - np.outer(p.com, p.com))


def _remainder(whole: Placed, part: Placed) -> Placed:
    """What is left of `whole` without `part` (its mass may be <= 0, its
    inertia unphysical: `Bike._check_layout` says so)."""
    mass = whole.mass - part.mass
    if mass <= 0:
        return Placed(mass, whole.com, whole.inertia)
    com = (whole.mass * whole.com - part.mass * part.com) / mass
    rest = Placed(mass, com, np.zeros((3, 3)))
    return Placed(mass, com, _about_origin(whole) - _about_origin(part) - _about_origin(rest))


def _xz(p) -> np.ndarray:
    return np.array([p[0], 0.0, p[1]], dtype=float)


def _axes(z: np.ndarray) -> np.ndarray:
    """The rotation whose z column is `z` (unit, in the x-z plane) and whose y column is the bike's y."""
    return np.column_stack([np.cross([0.0, 1.0, 0.0], z), [0.0, 1.0, 0.0], z])


@dataclass(frozen=True)
class SideView:
    """Points of the reference position, [x, z] in m from the ground below
    the pivot."""

    pivot: np.ndarray
    rear_axle: np.ndarray
    front_axle: np.ndarray
    steering_axis_point: np.ndarray
    #: Unit vector up the steering axis, [x, z].
    steering_axis: np.ndarray
    #: Steering axis where it meets the ground, x.
    steering_ground_x: float


class Bike(ParameterSet):
    """A validated motorcycle.

    >>> bike = Bike.load("pre_moto3")
    >>> round(bike.trail * 1e3, 1), round(bike.wheelbase * 1e3, 1)   # mm, derived
    """

    KIND, FOLDER = "bike", "bikes"
    SPEC = BikeSpec

    def __init__(self, raw: dict, where: str = "<dict>", folder: Path | None = None):
        super().__init__(raw, where, folder)
        self.tires = {end: self._tire(end) for end in ("front", "rear")}
        self.radii = {end: self._radius(end) for end in ("front", "rear")}
        self.side_view = self._side_view()
        self._check_layout()

    def with_tires(self, **tires: Tire) -> "Bike":
        """A copy on other tires (`front=`, `rear=`), with what derives from
        them (wheel radii, side view) derived again and checked."""
        import copy

        bike = copy.copy(self)
        bike.tires = {**self.tires, **tires}
        bike.radii = {end: bike._radius(end) for end in ("front", "rear")}
        bike.side_view = bike._side_view()
        bike._check_layout()
        return bike

    def _tire(self, end: str) -> Tire | None:
        name = getattr(self.spec.wheels, end).tire
        if name is None:
            return None
        path = Path(name)
        try:
            if path.suffix:
                return Tire.load(path if path.is_absolute() else self.folder / path)
            return Tire.load(name)
        except ParameterError as e:
            raise ParameterError(f"{self.where}: key 'wheels.{end}.tire': {e}") from None

    def _radius(self, end: str) -> float:
        tire = self.tires[end]
        if tire is None:
            return getattr(self.spec.wheels, end).knife_edge.radius
        return tire.spec.geometry.unloaded_radius

    def _fail(self, key: str, message: str):
        raise ParameterError(f"{self.where}: key '{key}': {message}")

    def _side_view(self) -> SideView:
        g = self.spec.geometry
        pivot = np.array([0.0, g.pivot_height])
        drop = g.pivot_height - self.radii["rear"]
        if abs(drop) > max(g.swingarm_length, 1e-9):
            self._fail("geometry.pivot_height", f"{g.pivot_height * 1e3:.1f} mm: the rear axle must be at the rear "
                       f"wheel's radius ({self.radii['rear'] * 1e3:.1f} mm) above the ground, within the swingarm's "
                       f"length ({g.swingarm_length * 1e3:.1f} mm) of the pivot")
        rear_axle = np.array([-math.sqrt(max(g.swingarm_length ** 2 - drop ** 2, 0.0)), self.radii["rear"]])
        eps = g.caster_angle
        up = np.array([-math.sin(eps), math.cos(eps)])
        forward = np.array([math.cos(eps), math.sin(eps)])
        h = np.asarray(g.steering_axis_point, dtype=float)
        # Down the axis from h by s, then forward by the offset, to the front axle at the wheel's radius.
        s = (h[1] + g.fork_offset * forward[1] - self.radii["front"]) / up[1]
        front_axle = h - s * up + g.fork_offset * forward
        return SideView(pivot=pivot, rear_axle=rear_axle, front_axle=front_axle, steering_axis_point=h,
                        steering_axis=up, steering_ground_x=float(h[0] - h[1] * up[0] / up[1]))

    @property
    def wheelbase(self) -> float:
        """Between the contact points at the reference position, m."""
        return float(self.side_view.front_axle[0] - self.side_view.rear_axle[0])

    @property
    def trail(self) -> float:
        """How far ahead of the front contact point the steering axis meets
        the ground, m: (R_f sin(caster) - offset) / cos(caster)."""
        return float(self.side_view.steering_ground_x - self.side_view.front_axle[0])

    def bodies(self) -> dict[str, "Placed"]:
        """Every rigid body of the bike, the rider's and the wheels included,
        placed at the reference position (mass, centre of mass and inertia
        tensor in the bike's axes)."""
        sv, b, w = self.side_view, self.spec.bodies, self.spec.wheels
        up = np.array([sv.steering_axis[0], 0.0, sv.steering_axis[1]])
        along = np.array([sv.pivot[0] - sv.rear_axle[0], 0.0, sv.pivot[1] - sv.rear_axle[1]])
        along = along / np.linalg.norm(along) if np.linalg.norm(along) > 0 else np.array([1.0, 0.0, 0.0])
        frames = {  # origin and rotation (columns: the body's x, y, z in the bike's axes)
            "rear_frame": (np.zeros(3), np.eye(3)),
            "steering": (_xz(sv.steering_axis_point), _axes(up)),
            "fork_lowers": (_xz(sv.front_axle), _axes(up)),
            "swingarm": (_xz(sv.pivot), _axes(np.array([-along[2], 0.0, along[0]]))),
        }
        out = {}
        for name, (origin, rot) in frames.items():
            body = getattr(b, name)
            if body is not None:
                com = origin + rot @ np.array([body.com[0], 0.0, body.com[1]])
                out[name] = Placed(body.mass, com, rot @ body.inertia.tensor() @ rot.T)
        if self.spec.rider is not None:
            r = self.spec.rider
            whole = Placed(r.mass, _xz(r.com), r.inertia.tensor())
            if (u := r.upper_body) is None:
                out["rider"] = whole
            else:
                out["rider_upper_body"] = Placed(u.mass, _xz(u.com), u.inertia.tensor())
                out["rider"] = _remainder(whole, out["rider_upper_body"])
        for end, axle in (("front", sv.front_axle), ("rear", sv.rear_axle)):
            wheel = getattr(w, end)
            tensor = np.diag([wheel.diametral_inertia, wheel.spin_inertia, wheel.diametral_inertia])
            out[f"{end}_wheel"] = Placed(wheel.mass, _xz(axle), tensor)
        return out

    @property
    def upper_body(self) -> "UpperBody | None":
        """The rider's leaning upper body, if the bike file gives one."""
        return self.spec.rider.upper_body if self.spec.rider is not None else None

    @property
    def mass(self) -> float:
        """Of the bike and its rider, kg."""
        return sum(b.mass for b in self.bodies().values())

    @property
    def centre_of_mass(self) -> np.ndarray:
        """Of the bike and its rider at the reference position, [x, z] m from the ground below the pivot."""
        parts = self.bodies().values()
        com = sum(p.mass * p.com for p in parts) / sum(p.mass for p in parts)
        return com[[0, 2]]

    def _check_layout(self):
        sv, g = self.side_view, self.spec.geometry
        gap = self.wheelbase - self.radii["front"] - self.radii["rear"]
        if gap <= 0:
            self._fail("geometry.steering_axis_point", f"the wheels overlap: the axles are {self.wheelbase * 1e3:.1f} "
                       f"mm apart, less than the sum of the radii ({(self.wheelbase - gap) * 1e3:.1f} mm)")
        if self.trail < g.minimum_trail:
            self._fail("geometry.fork_offset", f"the trail ({self.trail * 1e3:.1f} mm, derived) is below "
                       f"geometry.minimum_trail ({g.minimum_trail * 1e3:.1f} mm)")
        for name, body in self.bodies().items():
            key = {"rider": "rider", "rider_upper_body": "rider.upper_body", "front_wheel": "wheels.front",
                   "rear_wheel": "wheels.rear"}.get(name, f"bodies.{name}")
            if body.com[2] <= 0:
                self._fail(f"{key}.com", f"the centre of mass is {body.com[2] * 1e3:.1f} mm above the road: "
                           "it must be above it")
            lo, hi = sv.rear_axle[0] - self.radii["rear"], sv.front_axle[0] + self.radii["front"]
            if not (lo <= body.com[0] <= hi and body.com[2] <= MAX_COM_HEIGHT):
                self._fail(f"{key}.com", f"the centre of mass, [{body.com[0] * 1e3:.0f}, {body.com[2] * 1e3:.0f}] mm, "
                           f"lies outside the bike (between the wheels' outer edges, {lo * 1e3:.0f} to "
                           f"{hi * 1e3:.0f} mm, and at most {MAX_COM_HEIGHT * 1e3:.0f} mm up)")
        x, z = self.centre_of_mass
        if not sv.rear_axle[0] < x < sv.front_axle[0]:
            self._fail("bodies", f"the bike's centre of mass ({x * 1e3:.1f} mm from the pivot) lies outside the "
                       f"wheelbase ({sv.rear_axle[0] * 1e3:.1f} to {sv.front_axle[0] * 1e3:.1f} mm): it cannot stand")
        self._check_upper_body()
        self._check_drive()
        if self.spec.suspension is not None:
            for end in ("front", "rear"):
                s = getattr(self.spec.suspension, end)
                if s.reference_stroke > s.travel:
                    self._fail(f"suspension.{end}.reference_stroke", f"{s.reference_stroke * 1e3:.1f} mm is beyond "
                               f"the travel ({s.travel * 1e3:.1f} mm)")

    def _check_upper_body(self):
        """The upper body is a part of the rider: lighter, and leaving a
        rest that is a rigid body."""
        u = self.upper_body
        if u is None:
            return
        if u.mass >= self.spec.rider.mass:
            self._fail("rider.upper_body.mass", f"{u.mass:g} kg: must be less than the whole rider's "
                       f"({self.spec.rider.mass:g} kg)")
        moments = np.linalg.eigvalsh(self.bodies()["rider"].inertia)
        if moments[0] <= 0 or moments[2] > moments[0] + moments[1] + 1e-12 * moments[2]:
            self._fail("rider.upper_body.inertia", "the rider without the upper body would not be a rigid body "
                       f"(principal moments {_moments(moments)} kg*m^2): the upper body's inertia, mass or centre "
                       "of mass does not fit within the whole rider's")

    @property
    def rider_gains(self) -> RiderGains:
        """The rider's gains: the bike file's, or the defaults."""
        return self.spec.rider.gains if self.spec.rider is not None else RiderGains()

    def _check_drive(self):
        """The chain runs forward from the rear sprocket to the gearbox
        sprocket, which lies ahead of the rear axle, clear of it."""
        d = self.spec.drive
        if d is None:
            return
        axle = self.side_view.rear_axle
        gx, gz = d.gearbox_sprocket_centre
        span = math.hypot(gx - axle[0], gz - axle[1])
        if gx <= axle[0] or span <= d.gearbox_sprocket_radius + d.rear_sprocket_radius:
            self._fail("drive.gearbox_sprocket_centre", f"[{gx * 1e3:.1f}, {gz * 1e3:.1f}] mm: the gearbox sprocket must "
                       f"be ahead of the rear axle and clear of the rear sprocket ({span * 1e3:.1f} mm apart, the "
                       f"sprockets' radii sum to {(d.gearbox_sprocket_radius + d.rear_sprocket_radius) * 1e3:.1f} mm)")

    @property
    def fork_length(self) -> float:
        """From the steering-axis point down the axis to the front axle's foot, m."""
        sv = self.side_view
        return float(np.dot(sv.steering_axis_point - sv.front_axle, sv.steering_axis))

    def describe(self) -> dict:
        """What the geometry gives: trail, wheelbase, the axles, the mass and its centre."""
        sv = self.side_view
        x, z = self.centre_of_mass
        rear_contact = sv.rear_axle[0]
        return {
            "trail": f"{self.trail * 1e3:.1f} mm",
            "wheelbase": f"{self.wheelbase * 1e3:.1f} mm",
            "caster_angle": f"{math.degrees(self.spec.geometry.caster_angle):.2f} deg",
            "front_axle": f"[{sv.front_axle[0] * 1e3:.1f}, {sv.front_axle[1] * 1e3:.1f}] mm",
            "rear_axle": f"[{sv.rear_axle[0] * 1e3:.1f}, {sv.rear_axle[1] * 1e3:.1f}] mm",
            "fork_length (steering-axis point to axle, along the axis)": f"{self.fork_length * 1e3:.1f} mm",
            "mass": f"{self.mass:.1f} kg",
            "centre_of_mass": f"{(x - rear_contact) * 1e3:.1f} mm ahead of the rear contact, {z * 1e3:.1f} mm up",
            "front_static_load_share": f"{(x - rear_contact) / self.wheelbase:.3f}",
        }

    def __repr__(self) -> str:
        return f"Bike({self.name!r})"
