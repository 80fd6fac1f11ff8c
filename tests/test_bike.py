"""Bikes as data: the shipped bikes, what their geometry gives, their
MuJoCo model at rest, and the one-line errors of a bad bike file."""

import math
from pathlib import Path
from importlib import resources

import numpy as np
import pytest
import yaml

from tirelab import contract as core
from tirelab.errors import ParameterError
from tirelab.vehicle import Bike
from tirelab.vehicle.multibody import GRAVITY, Multibody

SHIPPED = ("meijaard_benchmark", "pre_moto3", "pre_moto3_fork_24.8", "pre_moto3_swingarm_526", "pre_moto3_moto3_tires")


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_bikes_load(name):
    bike = Bike.load(name)
    assert bike.name == name
    assert set(bike.describe()) >= {"trail", "wheelbase", "mass"}


def test_trail_and_wheelbase_follow_the_geometry():
    """Trail (R_f sin(e) - d) / cos(e) (Cossalter, Motorcycle Dynamics,
    ch. 1); the paper's variants: a more raked fork turns the steering axis
    about its point on the frame, a longer swingarm moves only the rear
    axle back."""
    base, fork, arm, moto3 = (Bike.load(n) for n in SHIPPED[1:])
    for bike in (base, fork, arm, moto3):
        g = bike.spec.geometry
        rf, e = bike.radii["front"], g.caster_angle
        assert bike.trail == pytest.approx((rf * math.sin(e) - g.fork_offset) / math.cos(e), abs=1e-12)
    assert base.wheelbase == pytest.approx(1.2907, abs=5e-4)  # the paper's Table 1: 1290 +- 77 mm
    assert abs(fork.wheelbase - 1.290) < 0.077 and abs(arm.wheelbase - 1.290) < 0.077
    drop = base.spec.geometry.pivot_height - base.radii["rear"]
    assert arm.wheelbase - base.wheelbase == pytest.approx(
        math.sqrt(0.526 ** 2 - drop ** 2) - math.sqrt(0.506 ** 2 - drop ** 2), abs=1e-12)
    assert fork.trail > base.trail and fork.wheelbase > base.wheelbase
    assert base.mass == pytest.approx(110 + 65)  # the paper's 110 kg bike and the assumed rider
    # On the smaller Moto3-size wheels at the same frame heights: a longer fork, a shorter trail.
    assert moto3.fork_length == pytest.approx(base.fork_length + (base.radii["front"] - moto3.radii["front"])
                                              / math.cos(base.spec.geometry.caster_angle), abs=1e-9)
    assert moto3.trail < base.trail


def test_the_upper_body_is_a_part_of_the_rider(tmp_path):
    """Splitting the rider into a welded rest and a leaning upper body moves
    no mass: the bike's mass, centre of mass and inertia about it are those
    of the whole rider welded (parallel axes), to round-off."""
    split = Bike.load("pre_moto3")
    spec = yaml.safe_load(resources.files("tirelab").joinpath("data/bikes/pre_moto3.yaml").read_text())
    del spec["rider"]["upper_body"]
    path = tmp_path / "welded.yaml"
    path.write_text(yaml.safe_dump(spec))
    welded = Bike.load(path)
    assert welded.upper_body is None and split.upper_body.mass == pytest.approx(38.0)
    assert split.mass == pytest.approx(welded.mass, rel=1e-15)
    np.testing.assert_allclose(split.centre_of_mass, welded.centre_of_mass, rtol=0, atol=1e-15)

    def inertia(bike):
        c = np.array([bike.centre_of_mass[0], 0.0, bike.centre_of_mass[1]])
        return sum(p.inertia + p.mass * ((p.com - c) @ (p.com - c) * np.eye(3) - np.outer(p.com - c, p.com - c))
                   for p in bike.bodies().values())
    np.testing.assert_allclose(inertia(split), inertia(welded), rtol=0, atol=1e-12)
    rest = split.bodies()["rider"]
    assert rest.mass == pytest.approx(27.0) and np.all(np.linalg.eigvalsh(rest.inertia) > 0)


def test_a_full_bike_rests_on_its_springs():
    """At rest on a stiff road: the road carries the weight, the front wheel
    its moment share about the rear contact, and the fork spring the front
    load along the axis less the weight of what it carries (statics,
    independent of the integrator)."""
    bike = Bike.load("pre_moto3")
    k = 2e5
    mb = Multibody(bike, contact=core.RigidRolling(stiffness=k, damping=3e3, creep=3e3), timestep=5e-4)
    m, d = mb.model, mb.data
    for _ in range(8000):
        mb.step()
    rolling = [mb.dof[n] for n in ("x", "front_spin", "rear_spin")]  # free to roll: no brake holds it
    assert np.abs(np.delete(d.qvel, rolling)).max() < 1e-9
    front, rear = mb.apply_road()
    fz_front, fz_rear = k * front, k * rear
    weight = bike.mass * GRAVITY
    assert fz_front + fz_rear == pytest.approx(weight, rel=1e-6)
    x_rear, x_front, x_com = d.xpos[m.body("rear_wheel").id][0], d.xpos[m.body("front_wheel").id][0], d.subtree_com[1][0]
    assert fz_front == pytest.approx(weight * (x_com - x_rear) / (x_front - x_rear), rel=1e-4)
    up = d.xmat[m.body("steering").id].reshape(3, 3) @ np.array(m.jnt_axis[m.joint("fork").id])
    q, q0, kf = d.qpos[m.jnt_qposadr[m.joint("fork").id]], m.qpos_spring[m.jnt_qposadr[m.joint("fork").id]], m.jnt_stiffness[m.joint("fork").id]
    carried = (bike.spec.wheels.front.mass + bike.spec.bodies.fork_lowers.mass) * GRAVITY
    assert -kf * (q - q0) + (fz_front - carried) * up[2] == pytest.approx(0.0, abs=1e-6 * weight)
    # The spring is preload + rate * stroke (stroke from full extension).
    f = bike.spec.suspension.front
    assert kf * (q - q0) == pytest.approx(f.preload + f.rate * (f.reference_stroke + q), rel=1e-12)


# -- bad bike files: one line naming the file and the key -----------------------------------------------

def write_variant(tmp_path: Path, changes: dict, base="pre_moto3") -> Path:
    path = tmp_path / "bike.yaml"
    path.write_text(yaml.safe_dump({"base": base, **changes}))
    return path


@pytest.mark.parametrize("changes, key, message", [
    ({"geometry": {"caster_angle": "60 deg"}}, "geometry.caster_angle", "60.0 deg: a steering axis between"),
    ({"geometry": {"fork_offset": "30 kg"}}, "geometry.fork_offset", "30 kg"),
    ({"geometry": {"steering_axis_point": ["-150 mm", "850 mm"]}}, "geometry.steering_axis_point", "the wheels overlap"),
    ({"geometry": {"fork_offset": "150 mm"}}, "geometry.fork_offset", "below geometry.minimum_trail"),
    ({"geometry": {"pivot_height": "900 mm"}}, "geometry.pivot_height", "within the swingarm's length"),
    ({"rider": {"mass": "400 kg", "com": ["-700 mm", "850 mm"], "upper_body": None}}, "bodies",
     "outside the wheelbase"),
    ({"rider": {"com": ["2000 mm", "850 mm"]}}, "rider.com", "lies outside the bike"),
    ({"rider": {"com": ["80 mm", "-50 mm"]}}, "rider.com", "above the road"),
    ({"bodies": {"steering": {"inertia": {"xx": "0.1 kg*m^2", "yy": "0.1 kg*m^2", "zz": "0.5 kg*m^2"}}}},
     "bodies.steering.inertia", "no rigid body"),
    ({"suspension": {"front": {"reference_stroke": "200 mm"}}}, "suspension.front.reference_stroke", "beyond"),
    ({"wheels": {"front": {"tire": "no_such_tire"}}}, "wheels.front.tire", "unknown tire"),
    ({"brakes": {"front_share": 1.5}}, "brakes.front_share", "less than or equal to 1"),
    ({"geometry": {"castor_angle": "20 deg"}}, "geometry.castor_angle", "Extra inputs"),
    ({"drive": {"gearbox_sprocket_centre": ["-600 mm", "400 mm"]}}, "drive.gearbox_sprocket_centre", "ahead of the rear axle"),
    ({"rider": {"lean_axis_height": "650 mm"}}, "rider.lean_axis_height", "Extra inputs"),
    ({"rider": {"upper_body": {"mass": "70 kg"}}}, "rider.upper_body.mass", "less than the whole rider's"),
    ({"bodies": {"rear_frame": {"com": ["200 mm", "8000 mm"]}}}, "bodies.rear_frame.com", "lies outside the bike"),
    ({"rider": {"upper_body": {"com": ["600 mm", "930 mm"]}}}, "rider.upper_body.inertia", "would not be a rigid body"),
    ({"rider": {"upper_body": {"stiffness": "-5 N*m/rad"}}}, "rider.upper_body.stiffness", "greater than 0"),
])
def test_a_bad_bike_is_one_line_naming_file_and_key(tmp_path, changes, key, message):
    path = write_variant(tmp_path, changes)
    with pytest.raises(ParameterError) as e:
        Bike.load(path)
    text = str(e.value)
    assert "\n" not in text and str(path) in text and f"'{key}'" in text and message in text, text


def test_a_missing_section_and_a_benchmark_with_springs_are_refused(tmp_path):
    raw = yaml.safe_load((Path(Bike.shipped()) / "pre_moto3.yaml").read_text())
    del raw["suspension"]
    path = tmp_path / "nosprings.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(ParameterError, match="a full bike needs suspension"):
        Bike.load(path)
    springs = yaml.safe_load((Path(Bike.shipped()) / "pre_moto3.yaml").read_text())["suspension"]
    with pytest.raises(ParameterError, match="benchmark bike is rigid.*remove suspension"):
        Bike.load(write_variant(tmp_path, {"suspension": springs}, base="meijaard_benchmark"))


def test_an_unknown_bike_lists_the_shipped_ones():
    with pytest.raises(ParameterError, match="unknown bike 'moto4'.*pre_moto3"):
        Bike.load("moto4")


def test_the_core_wheels_refuse_a_bad_config_and_bad_arrays():
    from tirelab import _core

    bike = Bike.load("meijaard_benchmark")
    mb = Multibody(bike, contact=core.RigidRolling(stiffness=1e6, damping=0.0, creep=1e6))
    from tirelab.vehicle.multibody import wheels_config

    cfg = wheels_config(bike, mb.model, core.RigidRolling(stiffness=1e6, damping=0.0, creep=1e6))
    bad = cfg.model_copy(update={"front": cfg.front.model_copy(update={"crown_radius": 0.5})})
    with pytest.raises(ValueError, match="wheels.front.crown_radius"):
        _core.Wheels(bad.to_json())
    d = mb.data
    with pytest.raises(ValueError, match="xfrc_applied: shape"):
        mb.wheels.apply(d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.qvel, np.zeros((2, 6)))
    with pytest.raises(ValueError, match="xmat: shape"):
        mb.wheels.apply(d.xpos, d.xmat[:2], d.xipos, d.cvel, d.subtree_com, d.qvel, d.xfrc_applied)
