"""tirelab: an open multi-physical racing tire model.

>>> import tirelab
>>> tire = tirelab.Tire.load("rear_180_55_ZR17")
>>> laps = tirelab.maneuvers.slalom(duration=60)
>>> result = tirelab.simulate_thermal(tire, laps["rear"], ribs=16)
>>> result.summary()["window"]
"""

from . import errors, maneuvers
from .telemetry import Telemetry
from .thermal import ThermalResult, simulate_thermal
from .tire import Tire

__all__ = ["Tire", "Telemetry", "ThermalResult", "simulate_thermal", "maneuvers", "errors"]
__version__ = "0.1.0"
