"""Thermal characterization from laser heating (the source paper's TRTLab
procedure): a laser heats a spot on the tread, cameras record the tread
around it and the inner liner behind it, and the layers' conductivity and
heat capacity are identified by fitting the experiment's 3D model (in the
Rust core) to the records, with their uncertainty.

>>> from tirelab.characterization import Experiment, fit
>>> result = fit(Experiment.load("laser_test.yaml"), Tire.load("rear_180_55_ZR17"))
>>> print(result.report())
"""

from .experiment import PROPERTIES, Experiment, Layer, laminate
from .fit import Fit, Parameter, fit
from .measurements import Measurement, read_measurement, write_frames_netcdf, write_points_csv

__all__ = ["PROPERTIES", "Experiment", "Fit", "Layer", "Measurement", "Parameter", "fit", "laminate",
           "read_measurement", "write_frames_netcdf", "write_points_csv"]
