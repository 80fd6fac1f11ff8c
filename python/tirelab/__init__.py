"""tirelab: an open multi-physical racing tire model.

>>> import tirelab
>>> tire = tirelab.Tire.load("rear_180_55_ZR17")
>>> laps = tirelab.maneuvers.slalom(duration=60)
>>> result = tirelab.simulate_thermal(tire, laps["rear"], ribs=16)
>>> result.summary()["window"]
>>> coupled = tirelab.simulate_tire(tire, laps["rear"], mechanics="mf", coupled=True)
>>> coupled.forces[["Fy", "grip", "T_grip"]]
"""

from . import errors, maneuvers
from .brush import Brush
from .coupled import TireResult, simulate_tire
from .magic_formula import MagicFormula
from .telemetry import Telemetry
from .thermal import ThermalResult, simulate_thermal
from .tir import TirFile
from .tire import Tire

__all__ = ["Tire", "Telemetry", "ThermalResult", "simulate_thermal", "TireResult", "simulate_tire", "MagicFormula",
           "TirFile", "Brush", "maneuvers", "errors"]
__version__ = "0.1.0"
