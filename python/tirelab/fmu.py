"""The coupled tire as an FMI 3.0 co-simulation FMU for vehicle simulators
(Simulink, Modelica tools, FMPy, driving simulators): `export(tire,
"rear.fmu")`, or `tirelab fmu export --tire NAME out.fmu`.

The FMU is self-contained, no Python inside: the native library of
`crates/tirelab-fmu` (built by `make`, or `cargo build --release -p
tirelab-fmu`) as `binaries/x86_64-linux/tirelab_tire.so`, the tire's configs
in `resources/`, and a model description whose variables the library lists
(inputs: the wheel state, `tirelab._core.WHEEL_INPUTS`; outputs: the tire's
forces, moments, spin, powers, grip, pressure, patch and layer temperatures,
`TIRE_OUTPUTS`; parameters: initial temperatures, inflation pressure,
mechanics step, road grip)."""

from __future__ import annotations

import ctypes
import json
import os
import platform
import zipfile
from importlib import resources
from pathlib import Path
from xml.sax.saxutils import quoteattr

from .errors import OutputError, ParameterError, TirelabError
from .files import written_whole
from .tire import Tire
from .units import Quantity

MODEL_IDENTIFIER = "tirelab_tire"
PLATFORM = "x86_64-linux"
#: Environment variable naming the library, instead of the package's copy.
LIBRARY_VARIABLE = "TIRELAB_FMU_LIBRARY"
#: SI units of the variables, as FMI's base-unit exponents.
BASE_UNITS = {
    "N": {"kg": 1, "m": 1, "s": -2}, "N*m": {"kg": 1, "m": 2, "s": -2}, "m/s": {"m": 1, "s": -1},
    "rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1}, "K": {"K": 1}, "Pa": {"kg": 1, "m": -1, "s": -2},
    "m": {"m": 1}, "m^2": {"m": 2}, "W": {"kg": 1, "m": 2, "s": -3}, "s": {"s": 1},
}


def library_path() -> Path:
    """The FMU's native library: $TIRELAB_FMU_LIBRARY, or the package's copy
    (`data/fmu/tirelab_tire.so`, put there by `make`)."""
    given = os.environ.get(LIBRARY_VARIABLE)
    path = Path(given) if given else Path(str(resources.files("tirelab") / "data" / "fmu" / f"{MODEL_IDENTIFIER}.so"))
    if not path.is_file():
        raise TirelabError(f"the FMU library {path} is not built: run 'make fmu' (cargo build --release -p "
                           f"tirelab-fmu, then copy target/release/libtirelab_fmu.so there or name it in ${LIBRARY_VARIABLE})")
    if platform.system() != "Linux" or platform.machine() not in ("x86_64", "AMD64"):
        raise TirelabError(f"the FMU is built for {PLATFORM} only, not {platform.system()} {platform.machine()}")
    return path


def describe(thermal_json: str, coupled_json: str, library: Path | None = None) -> dict:
    """The FMU's variables and instantiation token, as its library lists them."""
    lib = ctypes.CDLL(str(library or library_path()))
    lib.tirelab_fmu_describe.restype = ctypes.c_void_p
    lib.tirelab_fmu_describe.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_void_p)]
    lib.tirelab_fmu_free.argtypes = [ctypes.c_void_p]
    error = ctypes.c_void_p()
    out = lib.tirelab_fmu_describe(thermal_json.encode(), coupled_json.encode(), ctypes.byref(error))
    if not out:
        message = ctypes.string_at(error.value).decode() if error.value else "unknown error"
        lib.tirelab_fmu_free(error)
        raise ParameterError(f"the tire's configs do not build an FMU: {message}")
    try:
        return json.loads(ctypes.string_at(out).decode())
    finally:
        lib.tirelab_fmu_free(out)


def _units() -> dict[str, str]:
    from .telemetry import CHANNELS
    from .thermal import OUTPUT_UNITS

    return {**{c: u for c, (u, _, _) in CHANNELS.items()}, **OUTPUT_UNITS}


def model_description(tire: Tire, variables: list[dict], token: str, mechanics: str) -> str:
    units = _units()

    def unit_of(v: dict) -> str | None:
        u = v.get("unit") or ("s" if v["causality"] == "independent" else units.get(v["name"]))
        return u if u in BASE_UNITS else None

    used = sorted({u for v in variables if (u := unit_of(v))})
    unit_defs = "\n".join(
        f'    <Unit name={quoteattr(u)}><BaseUnit {" ".join(f"{k}={quoteattr(str(e))}" for k, e in BASE_UNITS[u].items())}/></Unit>'
        for u in used)
    rows = []
    for v in variables:
        attrs = {"name": v["name"], "valueReference": str(v["vr"]), "causality": v["causality"],
                 "variability": v["variability"]}
        if v.get("description"):
            attrs["description"] = v["description"]
        if (u := unit_of(v)) is not None:
            attrs["unit"] = u
        if "start" in v:
            attrs["start"] = repr(float(v["start"]))
        rows.append("    <Float64 " + " ".join(f"{k}={quoteattr(a)}" for k, a in attrs.items()) + "/>")
    outputs = [v["vr"] for v in variables if v["causality"] == "output"]
    structure = "\n".join([*(f'    <Output valueReference="{vr}"/>' for vr in outputs),
                           *(f'    <InitialUnknown valueReference="{vr}"/>' for vr in outputs)])
    from . import __version__

    description = (f"tirelab coupled tire {tire.name}: {mechanics} mechanics and the layered thermal model, "
                   "grip and pressure fed back")
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName={quoteattr(f"tirelab_{tire.name}")} instantiationToken={quoteattr(token)}
  description={quoteattr(description)} generationTool={quoteattr(f"tirelab {__version__}")} variableNamingConvention="flat">
  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true"
    canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="false" canSerializeFMUState="false"/>
  <UnitDefinitions>
{unit_defs}
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
    <Category name="logStatusFatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stepSize="0.001"/>
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
{structure}
  </ModelStructure>
</fmiModelDescription>
"""


def export(tire: Tire | str, path: str | Path, *, mechanics: str = "mf", coupled: bool = True, ribs: int | None = None,
           dt: Quantity | None = None, initial_temperature: Quantity = 293.15, mechanics_dt: Quantity | None = None) -> Path:
    """Writes the FMU of `tire` (a `Tire` or a shipped name or YAML) to
    `path`: its mechanics ("mf" or "brush"), coupled or not, its ribs and
    thermal step as `tirelab.coupled.tire_component` takes them. Written to a
    temporary name, then renamed."""
    from .coupled import DEFAULT_DT, MECHANICS_DT, _component_configs

    path = Path(path)
    if path.suffix.lower() != ".fmu":
        raise OutputError(f"{path}: an FMU's file name ends in .fmu")
    library = library_path()
    tire, thermal, mech = _component_configs(tire, mechanics, coupled, True, ribs, dt or DEFAULT_DT["averaged"],
                                             initial_temperature, mechanics_dt or MECHANICS_DT)
    described = describe(thermal, mech, library)
    xml = model_description(tire, described["variables"], described["token"], mechanics)
    if path.is_dir():
        raise OutputError(f"{path}: a folder, not a file")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with written_whole(path) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml)
            z.write(library, f"binaries/{PLATFORM}/{MODEL_IDENTIFIER}.so")
            z.writestr("resources/thermal.json", thermal)
            z.writestr("resources/coupled.json", mech)
    except OSError as e:
        raise OutputError(f"{path}: cannot write there: {e.strerror or e}") from None
    return path
