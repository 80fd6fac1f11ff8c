"""The Python-Rust contract: the typed models send exactly the fields the core
accepts (compared, recursively, with the core's JSON Schema), the core refuses
unknown and missing keys by name and the user sees that as a ParameterError
(or one CLI line), the channels are the core's, and the stub `_core.pyi`
matches the built module."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pydantic import ConfigDict, create_model

import tirelab
from helpers import constant_telemetry
from tirelab import _core, contract
from tirelab.errors import ParameterError
from tirelab.vehicle import Bike
from tirelab.vehicle.multibody import Multibody, wheels_config

ROOTS = {"ThermalConfig": contract.ThermalConfig, "CoupledConfig": contract.CoupledConfig,
         "BrushParams": contract.BrushParams, "MfParams": contract.MfParams,
         "WheelsConfig": contract.WheelsConfig, "BikeConfig": contract.BikeConfig,
         "ExperimentConfig": contract.ExperimentConfig}


# -- a canonical form of JSON Schema ---------------------------------------------------------------------

def shape(schema: dict, defs: dict):
    """What a value must look like, from a JSON Schema (schemars or pydantic):
    ("object", {name: (required, shape)}, closed), ("array", items, min, max),
    ("union", {variant key: shape}), ("nullable", shape), ("const", value) or
    the scalar type. Titles, descriptions, formats and defaults are left out."""
    while "$ref" in schema:
        schema = defs[schema["$ref"].rsplit("/", 1)[-1]]
    variants = schema.get("oneOf") or schema.get("anyOf")
    types = schema.get("type")
    if variants is None and isinstance(types, list):  # {"type": ["number", "null"]}
        variants = [{**schema, "type": t} for t in types]
    if variants is not None:
        alternatives = [shape(v, defs) for v in variants]
        nullable = "null" in alternatives
        alternatives = [a for a in alternatives if a != "null"]
        inner = alternatives[0] if len(alternatives) == 1 else ("union", {_variant_key(a): a for a in alternatives})
        return ("nullable", inner) if nullable else inner
    if "const" in schema:
        return ("const", schema["const"])
    if types == "object":
        required = set(schema.get("required", ()))
        fields = {name: (name in required, shape(p, defs)) for name, p in schema.get("properties", {}).items()}
        return ("object", fields, schema.get("additionalProperties") is False)
    if types == "array":
        return ("array", shape(schema["items"], defs), schema.get("minItems"), schema.get("maxItems"))
    return types


def _variant_key(variant) -> str:
    """A union variant by its tag (the field holding a constant), or by its
    field names (an externally tagged variant: one field)."""
    fields = variant[1]
    for name, (_, s) in fields.items():
        if s[0] == "const":
            return f"{name}={s[1]}"
    return "+".join(sorted(fields))


def mismatches(core, py, path="") -> list[str]:
    """Where the Python shape `py` would send something the core's shape
    `core` refuses: an unknown or missing field, an optional field for a
    required one, a different nullability, type or variant set."""
    if core[0] == "object" and py[0] == "object":
        out = [f"{path}: accepts unknown fields ({who})" for who, closed in (("core", core[2]), ("Python", py[2]))
               if not closed]
        out += [f"{path}.{n}: sent by Python, unknown to the core" for n in py[1].keys() - core[1].keys()]
        out += [f"{path}.{n}: read by the core, not sent by Python" for n in core[1].keys() - py[1].keys()]
        for n in core[1].keys() & py[1].keys():
            (core_required, c), (py_required, p) = core[1][n], py[1][n]
            if core_required and not py_required:
                out.append(f"{path}.{n}: required by the core, optional in Python")
            out += mismatches(c, p, f"{path}.{n}")
        return out
    if core[0] == py[0] and core[0] in ("nullable", "union", "array"):
        if core[0] == "nullable":
            return mismatches(core[1], py[1], path)
        if core[0] == "array":
            extra = [f"{path}: length {py[2:]} in Python, {core[2:]} in the core"] if core[2:] != py[2:] else []
            return extra + mismatches(core[1], py[1], f"{path}[]")
        keys = core[1].keys() | py[1].keys()
        out = [f"{path}: variant {k} only in {'Python' if k in py[1] else 'the core'}" for k in keys
               if (k in py[1]) != (k in core[1])]
        for k in core[1].keys() & py[1].keys():
            out += mismatches(core[1][k], py[1][k], f"{path}<{k}>")
        return out
    return [] if core == py else [f"{path}: {py} in Python, {core} in the core"]


def core_shape(root: str):
    schema = contract.SCHEMAS[root]
    return shape(schema, schema.get("$defs", {}))


def python_shape(model):
    schema = model.model_json_schema(mode="serialization")
    return shape(schema, schema.get("$defs", {}))


# -- the typed models against the core's structures ------------------------------------------------------

@pytest.mark.parametrize("root", ROOTS)
def test_python_models_send_exactly_what_the_core_reads(root):
    assert mismatches(core_shape(root), python_shape(ROOTS[root]), root) == []


def test_the_comparison_sees_a_misspelt_or_missing_field():
    """The check above can fail: a model with a misspelt field, or without a
    switchable section, is caught."""
    misspelt = create_model("Friction", __base__=contract.CoreModel, share_to_tyre=(float, ...))
    assert mismatches(core_shape("ThermalConfig")[1]["friction"][1], ("nullable", python_shape(misspelt))) == [
        ".share_to_tyre: sent by Python, unknown to the core", ".share_to_tire: read by the core, not sent by Python"]
    class Lax(contract.CoreModel):
        model_config = ConfigDict(json_schema_serialization_defaults_required=False)

    fields = {n: (f.annotation, f) for n, f in contract.ThermalConfig.model_fields.items() if n != "friction"}
    fields["friction"] = (contract.Friction | None, None)  # optional: might be left out
    lax = create_model("ThermalConfig", __base__=Lax, **fields)
    assert mismatches(core_shape("ThermalConfig"), python_shape(lax)) == [
        ".friction: required by the core, optional in Python"]


def test_switchable_sections_are_the_tire_mechanisms():
    fields = core_shape("ThermalConfig")[1]
    switchable = {n for n, (required, s) in fields.items() if required and s[0] == "nullable"}
    # and a start other than uniform (the band's, the wheel's), a warmer's blanket, an infrared sensor, a probe
    assert switchable == {*tirelab.tire.MECHANISMS, "initial_field", "initial_wheel", "blanket", "infrared", "probe"}


def conforms(value, s, path="") -> list[str]:
    """Where a JSON value does not fit a shape of the core."""
    if s[0] == "nullable":
        return [] if value is None else conforms(value, s[1], path)
    if s[0] == "union":
        fits = [conforms(value, v, path) for v in s[1].values()]
        return [] if any(not f for f in fits) else min(fits, key=len)
    if s[0] == "object":
        out = [f"{path}.{k}: unknown field" for k in value.keys() - s[1].keys()]
        out += [f"{path}.{k}: missing" for k, (required, _) in s[1].items() if required and k not in value]
        for k in value.keys() & s[1].keys():
            out += conforms(value[k], s[1][k][1], f"{path}.{k}")
        return out
    if s[0] == "array":
        return [e for i, v in enumerate(value) for e in conforms(v, s[1], f"{path}[{i}]")]
    if s[0] == "const":
        return [] if value == s[1] else [f"{path}: {value!r} is not {s[1]!r}"]
    kinds = {"number": (int, float), "integer": (int,), "boolean": (bool,), "string": (str,)}
    return [] if isinstance(value, kinds[s]) else [f"{path}: {value!r} is not a {s}"]


def built_configs():
    """What the builders send, over every variant they can build."""
    rear = tirelab.Tire.load("rear_180_55_ZR17")
    kw = dict(ribs=4, sectors=1, dt=0.1, initial_temperature=300.0, initial_air_temperature=300.0)
    yield "ThermalConfig", rear.core_config(**kw)
    yield "ThermalConfig", rear.override({"heat_exchange.outside_convection.law": "constant",
                                          "heat_exchange.outside_convection.h": "20 W/(m^2*K)"}).core_config(**kw)
    yield "ThermalConfig", rear.without(*tirelab.tire.MECHANISMS).core_config(**{**kw, "fixed_inner_air": True})
    for mechanics in ("mf", "brush"):
        yield "CoupledConfig", tirelab.coupled.mechanics_config(rear, mechanics, coupled=True)
    textured = rear.override({"mechanics.brush.texture": {"source": "test texture", "mean_profile_depth": "0.6 mm"}})
    yield "BrushParams", tirelab.brush.core_params(textured.spec.mechanics.brush)
    yield "BrushParams", tirelab.brush.core_params(rear.override({"mechanics.brush.vertical": None}).spec.mechanics.brush)
    wlf = rear.override({"mechanics.grip": {"source": "test master curve", "law": "wlf", "c1": 8.86, "c2": 101.6,
                                            "reference_temperature": "20 degC", "master_curve": [[-6, 0.6], [6, 1.2]]}})
    yield "CoupledConfig", tirelab.coupled.mechanics_config(wlf, "brush", coupled=False)
    yield "MfParams", tirelab.MagicFormula.load("MagicFormula62_Parameters").params
    mb = Multibody(Bike.load("pre_moto3"), contact=contract.RigidRolling(stiffness=2e5, damping=1e3, creep=1e3))
    yield "WheelsConfig", wheels_config(mb.bike, mb.model, contract.RigidRolling(stiffness=2e5, damping=1e3, creep=1e3))
    from tirelab.vehicle import maneuvers, rides

    yield "BikeConfig", rides._config(mb.bike, mb, maneuvers.straight(length="10 m"), rides._gains(mb.bike, None), 298.0, 308.0, 0.01)
    from tirelab.characterization import Experiment

    shipped = Experiment.load(Path(tirelab.__file__).parent / "data" / "experiments" / "laser_rear_180.yaml")
    yield "ExperimentConfig", shipped.config(shipped.laminate(rear), {"tread": (np.array([0.0, 1.0]), np.zeros((1, 2)))})


def test_what_the_builders_send_fits_the_core_and_is_accepted():
    seen = set()
    for root, model in built_configs():
        sent = json.loads(model.to_json())
        assert conforms(sent, core_shape(root), root) == []
        seen.add(root)
        if root == "ThermalConfig":
            _core.ThermalStepper(model.to_json(), 0.0)
        elif root == "BrushParams":
            _core.BrushStepper(model.to_json())
        elif root == "MfParams":
            _core.MagicFormula(model.to_json())
        elif root == "WheelsConfig":
            _core.Wheels(model.to_json())
        elif root == "BikeConfig":
            front, rear = (tirelab.coupled._component_configs(e, "mf", True, True, 2, 0.1, 298.0, 1e-3)
                           for e in ("front_120_70_ZR17", "rear_180_55_ZR17"))
            _core.BikeStepper(model.to_json(), front[1], front[2], rear[1], rear[2], 0.0)
        elif root == "ExperimentConfig":
            assert _core.laser_experiment(model.to_json())[0].shape == (2, 1)
    assert seen == set(ROOTS)


def test_a_non_finite_value_is_refused_before_the_core():
    # The tire spec refuses it by key (docs/conventions.md, errors) ...
    with pytest.raises(ParameterError, match=r"rear_180_55_ZR17.yaml \(overridden\): "
                                             r"key 'heat_exchange.road_conduction.constant.conductance': .*finite"):
        tirelab.Tire.load("rear_180_55_ZR17").override(
            {"heat_exchange.road_conduction.constant": {"conductance": "inf W/(m^2*K)"}})
    # ... and the contract's models too, for a value a builder computes.
    with pytest.raises(ParameterError, match=r"rear.yaml: ConstantRoadConduction.conductance: .*finite"):
        with contract.reported("rear.yaml"):
            contract.ConstantRoadConduction(conductance=float("inf"))


# -- the core's refusals, as the user sees them -----------------------------------------------------------

def _altered_config(change):
    """Tire.core_config whose JSON goes through `change(dict)` (a builder bug)."""
    real = tirelab.Tire.core_config

    class Altered:
        def __init__(self, model):
            self.model = model

        def to_json(self):
            d = json.loads(self.model.to_json())
            change(d)
            return json.dumps(d)

    return lambda self, **kw: Altered(real(self, **kw))


def _rename(d, old, new):
    d[new] = d.pop(old)


@pytest.mark.parametrize("change, key, message", [
    (lambda d: _rename(d, "friction", "frictionn"), "config.frictionn", "unknown field"),
    (lambda d: d.pop("road_conduction"), "config.road_conduction", "missing field"),
    (lambda d: d["inner_air"].pop("fixed_temperature"), "config.inner_air.fixed_temperature", "missing field"),
    (lambda d: d["layers"][2]["material"].update(colour=1), "config.layers[2].material.colour", "unknown field"),
])
def test_core_refusals_name_the_file_and_key(monkeypatch, change, key, message):
    monkeypatch.setattr(tirelab.Tire, "core_config", _altered_config(change))
    with pytest.raises(ParameterError) as e:
        tirelab.simulate_thermal("rear_180_55_ZR17", constant_telemetry(1.0, Fz=1000.0, vx=20.0))
    text = str(e.value)
    assert text.startswith(str(tirelab.Tire.load("rear_180_55_ZR17").where) + ": ")
    assert f"rear_180_55_ZR17.yaml: {key}: {message}" in text


def test_coupled_refusals_name_the_key(monkeypatch):
    real = tirelab.coupled.mechanics_config

    class Misspelt:
        def __init__(self, model):
            self.model = model

        def to_json(self):
            d = json.loads(self.model.to_json())
            d["mechanics"]["mf"]["transientt"] = d["mechanics"]["mf"].pop("transient")
            return json.dumps(d)

    monkeypatch.setattr(tirelab.coupled, "mechanics_config", lambda *a, **k: Misspelt(real(*a, **k)))
    with pytest.raises(ParameterError, match=r"rear_180_55_ZR17.yaml: coupled.mechanics.mf.transientt: unknown field"):
        tirelab.simulate_tire("rear_180_55_ZR17", constant_telemetry(1.0, Fz=1000.0, vx=20.0))


CLI_WITH_A_BUILDER_BUG = """
import json, sys
import tirelab
real = tirelab.Tire.core_config
class Misspelt:
    def __init__(self, model):
        self.model = model
    def to_json(self):
        d = json.loads(self.model.to_json())
        d["frictionn"] = d.pop("friction")
        return json.dumps(d)
tirelab.Tire.core_config = lambda self, **kw: Misspelt(real(self, **kw))
sys.argv = ["tirelab", *sys.argv[1:]]
from tirelab.cli import main
main()
"""


def test_cli_reports_a_core_refusal_as_one_line(tmp_path):
    tel = constant_telemetry(1.0, Fz=1000.0, vx=20.0).write(tmp_path / "tel.csv")
    r = subprocess.run([sys.executable, "-c", CLI_WITH_A_BUILDER_BUG, "thermal", str(tel), "--tire", "rear_180_55_ZR17",
                        "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert lines[0].startswith("tirelab: error: ") and lines[0].endswith("rear_180_55_ZR17.yaml: config.frictionn: unknown field")


# -- channels by name -------------------------------------------------------------------------------------

def test_the_channels_python_sends_are_the_core_ones():
    tel = constant_telemetry(1.0, Fz=1000.0, vx=20.0)
    assert list(tel.channels_si()) == ["t", *_core.INPUT_CHANNELS]
    assert tirelab.telemetry.INPUTS == tuple(_core.INPUT_CHANNELS) == contract.INPUT_CHANNELS
    assert set(tirelab.telemetry.LIMITS) == {"t", *_core.INPUT_CHANNELS}
    assert "vy" not in _core.INPUT_CHANNELS
    assert tirelab.tire.LAYERS == tuple(_core.LAYER_NAMES)


def _stepper():
    tire = tirelab.Tire.load("rear_180_55_ZR17")
    cfg = tire.core_config(ribs=2, sectors=1, dt=0.1, initial_temperature=300.0, initial_air_temperature=300.0)
    return _core.ThermalStepper(cfg.to_json(), 0.0)


def test_steppers_refuse_a_missing_or_unknown_channel_by_name():
    inputs = constant_telemetry(1.0, Fz=1000.0, vx=20.0).channels_si()
    stepper = _stepper()
    stepper.run(inputs, 5, 1)
    with pytest.raises(ValueError, match="input channel 'slip_angle': missing"):
        stepper.run({k: v for k, v in inputs.items() if k != "slip_angle"}, 5, 1)
    with pytest.raises(ValueError, match="input channel 'vy': unknown"):
        stepper.run({**inputs, "vy": inputs["vx"]}, 5, 1)
    with pytest.raises(ValueError, match="input channel 'omega': 1 samples, t has 2"):
        stepper.run({**inputs, "omega": inputs["omega"][:1]}, 5, 1)
    sample = {c: 0.0 for c in _core.INPUT_CHANNELS} | {"T_air": 300.0, "T_track": 300.0}
    stepper.step(**sample)
    with pytest.raises(ValueError, match="input channel 'vy': unknown"):
        stepper.step(**sample, vy=0.0)
    with pytest.raises(ValueError, match="input channel 'camber': missing"):
        stepper.step(**{k: v for k, v in sample.items() if k != "camber"})


def test_outputs_come_back_by_name():
    stepper = _stepper()
    stepper.run(constant_telemetry(1.0, Fz=1000.0, vx=20.0).channels_si(), 5, 1)
    out = stepper.take_outputs()
    n = len(out["t"])
    assert list(out["energy"]) == _core.ENERGY_TERMS and list(out["patch"]) == _core.PATCH_OUTPUTS
    assert out["layers"].shape == (n, len(_core.LAYER_NAMES)) and out["ribs"].shape == (n, 2, len(_core.LAYER_NAMES))
    assert all(v.shape == (n,) for v in out["energy"].values())
    tel = constant_telemetry(1.0, Fz=1000.0, vx=20.0, slip_angle=0.02)
    run = tirelab.simulate_tire("rear_180_55_ZR17", tel, ribs=2, probe="3 mm")
    assert list(run.forces.columns) == _core.TIRE_OUTPUTS
    assert run.forces["Fy"].abs().max() > 0 and np.isfinite(run.forces.to_numpy()).all()
    # A sensor not fitted: its columns NaN in the forces, absent from the channels.
    bare = tirelab.simulate_tire("rear_180_55_ZR17", tel, ribs=2)
    assert bare.forces["T_probe_centre"].isna().all() and "T_probe_centre" not in bare.channels
    assert np.isfinite(bare.forces["T_ir_centre"]).all() and "T_ir_centre" in bare.channels


def test_a_vy_column_is_ignored(tmp_path):
    tel = constant_telemetry(1.0, Fz=1000.0, vx=20.0, slip_angle=0.02)
    df = tel.to_dataframe()
    df["vy[m/s]"] = 123.0  # inconsistent with vx tan(slip_angle): not read
    df.to_csv(tmp_path / "with_vy.csv", index=False)
    read = tirelab.Telemetry.read(tmp_path / "with_vy.csv")
    assert "vy" not in read.data and list(read.data) == ["t", *_core.INPUT_CHANNELS]
    a = tirelab.simulate_thermal("rear_180_55_ZR17", read, ribs=2)
    b = tirelab.simulate_thermal("rear_180_55_ZR17", tel, ribs=2)
    assert np.array_equal(a.channels.to_numpy(), b.channels.to_numpy())


# -- the stub --------------------------------------------------------------------------------------------

def test_stub_matches_the_built_module():
    """mypy's stubtest: every class, function and constant of `_core`, with
    its signature, against `python/tirelab/_core.pyi`."""
    package = Path(tirelab.__file__).parent
    assert (package / "_core.pyi").exists()
    env = {**os.environ, "MYPYPATH": str(package.parent)}
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "tirelab._core", "--mypy-config-file", os.devnull],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
