"""tirelab: an open multi-physical racing tire model.

>>> import tirelab
>>> tire = tirelab.Tire.load("rear_180_55_ZR17")
>>> laps = tirelab.maneuvers.slalom(duration=60)
>>> result = tirelab.simulate_thermal(tire, laps["rear"], ribs=16)
>>> result.summary()["window"]
>>> coupled = tirelab.simulate_tire(tire, laps["rear"], mechanics="mf", coupled=True)
>>> coupled.forces[["Fy", "grip", "T_grip"]]
"""

from importlib import import_module
from importlib.util import find_spec
from typing import TYPE_CHECKING

# The public names, each from the module that owns it. They load on first use
# (PEP 562), so that `import tirelab` stays cheap and loads neither pint and
# its optional scipy, nor pandas or xarray, until a model is used.
_EXPORTS = {
    "Tire": "tire", "Telemetry": "telemetry", "ThermalResult": "thermal", "simulate_thermal": "thermal",
    "TireResult": "coupled", "simulate_tire": "coupled", "MagicFormula": "magic_formula", "TirFile": "tir",
    "Brush": "brush", "RunSpec": "runs", "Numerics": "runs", "Mechanics": "runs", "run": "runs",
    "ride": "vehicle.rides", "warm": "warmers", "TireState": "warmers",
}
_MODULES = ("maneuvers", "errors", "vehicle", "study")

__all__ = [*_EXPORTS, *_MODULES]
__version__ = "0.1.0"


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    elif not name.startswith("_") and find_spec(f"{__name__}.{name}") is not None:
        value = import_module(f".{name}", __name__)  # a submodule, as after an eager import
    else:
        raise AttributeError(f"module 'tirelab' has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__():
    return sorted([*globals(), *__all__])


if TYPE_CHECKING:
    from . import errors, maneuvers, study, vehicle
    from .brush import Brush
    from .coupled import TireResult, simulate_tire
    from .magic_formula import MagicFormula
    from .runs import Mechanics, Numerics, RunSpec, run
    from .telemetry import Telemetry
    from .thermal import ThermalResult, simulate_thermal
    from .tir import TirFile
    from .tire import Tire
    from .vehicle.rides import ride
