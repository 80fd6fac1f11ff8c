"""Tire parameter sets: loading, overrides, switches, and errors naming file and key."""

from __future__ import annotations

import math

import pytest
import yaml

import tirelab
from tirelab.errors import ParameterError


def test_shipped_tires_load_with_derived_sizes():
    assert {"rear_180_55_ZR17", "front_120_70_ZR17"} <= set(tirelab.Tire.names())
    rear = tirelab.Tire.load("rear_180_55_ZR17")
    g = rear.spec.geometry
    assert g.unloaded_radius == pytest.approx(0.4318 / 2 + 0.55 * 0.180)
    assert g.tread_width == pytest.approx(2 * 0.090 * math.radians(60))
    front = tirelab.Tire.load("front_120_70_ZR17")
    assert front.spec.position == "front"
    assert front.spec.materials == rear.spec.materials  # inherited through `base`


def test_each_shipped_tire_and_its_magic_formula_are_one_tire():
    """The thermal tire and the .tir it names agree on what both hold (one
    owner each in a run: the YAML's; a mismatch would mean two tires): the
    unloaded radius and width, the inflation pressure, the vertical
    stiffness at it (the YAML's patch law). And that stiffness is within 10 %
    of a pressurized torus pressed flat (measured 4.9-5.8 %), which carries p
    times its patch, an ellipse of semi-axes sqrt(2 R0 d) and sqrt(2 rho d):
    k = 2 pi p sqrt(R0 rho)."""
    names = tirelab.Tire.names()
    assert {"rear_180_55_ZR17", "front_120_70_ZR17", "rear_115_75_R17", "front_95_75_R17"} <= set(names)
    for name in names:
        tire = tirelab.Tire.load(name)
        tir = tirelab.MagicFormula.of_tire(tire).tir
        g, cp, p = tire.spec.geometry, tire.spec.contact_patch, tire.spec.inflation.pressure
        assert tir["UNLOADED_RADIUS"] == pytest.approx(g.unloaded_radius, abs=1e-4), name
        assert tir["WIDTH"] == pytest.approx(g.section_width, rel=1e-9), name
        assert tir["INFLPRES"] == pytest.approx(p, rel=1e-9), name
        k = cp.stiffness_at_zero_pressure + cp.stiffness_per_bar * p / 1e5
        assert tir["VERTICAL_STIFFNESS"] == pytest.approx(k, rel=2e-3), name
        membrane = 2 * math.pi * p * math.sqrt(g.unloaded_radius * g.crown_radius)
        assert abs(k / membrane - 1) < 0.10, (name, k, membrane)


def test_every_section_names_its_source():
    for name in tirelab.Tire.names():
        spec = tirelab.Tire.load(name).spec
        for section in (spec.geometry, spec.inflation, spec.window, spec.contact_patch, *spec.materials.values(),
                        *(getattr(spec.heat_exchange, m) for m in type(spec.heat_exchange).model_fields)):
            assert len(section.source) > 10


def test_override_and_switch_off():
    rear = tirelab.Tire.load("rear_180_55_ZR17")
    warm = rear.override({"window.lower": "85 degC"})
    assert warm.spec.window.lower == pytest.approx(358.15)
    off = rear.without("road_conduction", "friction")
    assert not off.spec.heat_exchange.road_conduction.enabled
    assert off.core_config(ribs=4, sectors=1, dt=0.1, initial_temperature=300, initial_air_temperature=300).friction is None
    assert rear.without("radiation").core_config(ribs=4, sectors=1, dt=0.1, initial_temperature=300,
                                                 initial_air_temperature=300).radiation is None
    with pytest.raises(ParameterError, match="unknown mechanism 'conduction'"):
        rear.without("conduction")


def test_yaml_file_with_base(tmp_path):
    p = tmp_path / "mine.yaml"
    p.write_text(yaml.safe_dump({"base": "rear_180_55_ZR17", "name": "mine",
                                 "inflation": {"pressure": "1.7 bar"}}))
    t = tirelab.Tire.load(p)
    assert t.name == "mine"
    assert t.spec.inflation.pressure == pytest.approx(1.7e5)


@pytest.mark.parametrize("change, message", [
    ({"geometry": {"crown_radius": "90"}}, "key 'geometry.crown_radius': '90' needs a unit"),
    ({"geometry": {"crown_radius": "90 kg"}}, "key 'geometry.crown_radius': '90 kg' is not a quantity of"),
    ({"window": {"lower": "120 degC"}}, "key 'window': needs lower < optimum < upper"),
    ({"layers": {"belt": {"nodes": 0}}}, "key 'layers.belt.nodes'"),
    ({"heat_exchange": {"friction": {"share_to_tire": 1.5}}}, "key 'heat_exchange.friction.share_to_tire'"),
    ({"heat_exchange": {"friction": {"colour": "red"}}}, "key 'heat_exchange.friction.colour': Extra inputs"),
    ({"materials": {"tread": {"specific_heat": {"unit": "J/(kg*K)", "points": [[100, 1], [50, 2]]}}}},
     "temperatures must increase strictly"),
    ({"mechanics": {"brush": {"camber_spin_factor": 0.5}}},
     "camber_spin_factor: set from the Magic Formula's camber stiffness"),
])
def test_bad_parameters_name_file_and_key(tmp_path, change, message):
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump({"base": "rear_180_55_ZR17", **change}))
    with pytest.raises(ParameterError) as e:
        tirelab.Tire.load(p)
    assert str(p) in str(e.value) and message in str(e.value)


def test_unknown_tire_lists_the_shipped_ones():
    with pytest.raises(ParameterError, match="unknown tire 'slick'.*rear_180_55_ZR17"):
        tirelab.Tire.load("slick")


def test_ribs_out_of_range():
    with pytest.raises(ParameterError, match="ribs = 17: a tire has 1 to 16 ribs"):
        tirelab.simulate_thermal("rear_180_55_ZR17", tirelab.maneuvers.corner(duration=1.0)["rear"], ribs=17)


def test_explicit_stability_limit_is_reported():
    tel = tirelab.maneuvers.corner(duration=90.0)["rear"]
    with pytest.raises(ParameterError, match="dt: .* exceeds the stability limit"):
        tirelab.simulate_thermal("rear_180_55_ZR17", tel, sectors=720, dt=60.0)
