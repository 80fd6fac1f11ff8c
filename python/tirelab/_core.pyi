"""Typed signatures of `tirelab._core`, the PyO3 bindings of the Rust core
(crates/tirelab-py). Checked against the built module by
`python -m mypy.stubtest tirelab._core` (tests/test_contract.py).

The contract is by name: configurations are JSON texts of the structures of
`config_schema()` (built by `tirelab.contract`), inputs are mappings of the
names below to 1-D float64 arrays, outputs mappings of names to arrays."""

from collections.abc import Sequence
from typing import TypedDict, final, type_check_only

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BRUSH_INPUTS", "BRUSH_OUTPUTS", "BrushStepper", "CoupledStepper", "ENERGY_TERMS", "INPUT_CHANNELS", "LAYER_NAMES",
    "MF_INPUTS", "MF_LIMIT_NAMES", "MF_OUTPUTS", "MF_VERTICAL_INPUTS", "MagicFormula", "MfStepper",
    "PATCH_OUTPUTS", "TIRE_OUTPUTS", "ThermalStepper", "TirePairStepper", "TireStepper", "VEHICLE_CHANNELS", "WHEEL_INPUTS", "WHEEL_TEMPERATURES", "WORK_NAMES", "Wheels", "BikeStepper",
    "SENSOR_CHANNELS", "config_schema", "mf_parameter_names", "needle_probe", "laser_experiment",
]

#: Input channels of the thermal and coupled steppers (a series also has `t`).
INPUT_CHANNELS: list[str]
#: The channels a ride records of the vehicle (`BikeStepper.records`).
VEHICLE_CHANNELS: list[str]
#: Where `BikeStepper.work` books the work of the applied forces, J.
WORK_NAMES: list[str]
#: Layers from the tread surface inwards.
LAYER_NAMES: list[str]
#: Cumulative energy terms, J.
ENERGY_TERMS: list[str]
#: Contact patch outputs per record: length, width, area, y_centre (m, m^2).
PATCH_OUTPUTS: list[str]
#: The wheel's temperatures per record, K (with a wheel): rim, left and right sidewall means.
WHEEL_TEMPERATURES: list[str]
#: The sensor channels, K: infrared then needle probe, at the tread's left, centre and right.
SENSOR_CHANNELS: list[str]
#: What the coupled model records per instant (the tire's output over the recorded thermal step).
#: The wheel state a tire component takes per step (keywords of `TireStepper.step`).
WHEEL_INPUTS: list[str]
#: What a tire component returns per step.
TIRE_OUTPUTS: list[str]
BRUSH_INPUTS: list[str]
BRUSH_OUTPUTS: list[str]
MF_INPUTS: list[str]
MF_VERTICAL_INPUTS: list[str]
MF_OUTPUTS: list[str]
#: The bits of the Magic Formula's clamped-limit mask, lowest first.
MF_LIMIT_NAMES: list[str]

@type_check_only
class ThermalOutputs(TypedDict):
    t: NDArray[np.float64]
    #: (rows, LAYER_NAMES)
    layers: NDArray[np.float64]
    #: (rows, ribs, LAYER_NAMES)
    ribs: NDArray[np.float64]
    inner_air_temperature: NDArray[np.float64]
    inner_air_pressure: NDArray[np.float64]
    #: {ENERGY_TERMS name: (rows,)}
    energy: dict[str, NDArray[np.float64]]
    #: {PATCH_OUTPUTS name: (rows,)}
    patch: dict[str, NDArray[np.float64]]
    #: (rows, ribs) what an infrared sensor reads on each rib, K; (rows, 0) without one
    infrared: NDArray[np.float64]
    #: {WHEEL_TEMPERATURES name: (rows,)}, empty without a wheel
    wheel: dict[str, NDArray[np.float64]]
    #: {SENSOR_CHANNELS name: (rows,)} of the sensors configured
    sensors: dict[str, NDArray[np.float64]]

@type_check_only
class CoupledOutputs(ThermalOutputs):
    #: {TIRE_OUTPUTS name: (rows,)}
    mechanics: dict[str, NDArray[np.float64]]

def mf_parameter_names() -> list[str]: ...
def config_schema() -> str: ...
def needle_probe(depths: Sequence[float], temps: Sequence[float], depth: float) -> float: ...
def laser_experiment(config_json: str) -> list[NDArray[np.float64]]: ...

@final
class ThermalStepper:
    def __new__(cls, config_json: str, t0: float) -> ThermalStepper: ...
    def run(self, inputs: dict[str, NDArray[np.float64]], n_steps: int, output_every: int, reserve_rows: int = 0) -> None: ...
    def step(self, **sample: float) -> None: ...
    def take_outputs(self) -> ThermalOutputs: ...
    def temperatures(self) -> NDArray[np.float64]: ...
    def wheel_state(self) -> list[float]: ...
    def node_depths(self) -> NDArray[np.float64]: ...
    def node_layers(self) -> list[int]: ...
    def rib_centres(self) -> NDArray[np.float64]: ...
    def energy(self) -> dict[str, float]: ...
    def energy_residual(self) -> float: ...
    def cell_count(self) -> int: ...
    @property
    def time(self) -> float: ...

    @property
    def inner_air_temperature(self) -> float: ...
    @property
    def inner_air_pressure(self) -> float: ...

@final
class CoupledStepper:
    def __new__(cls, thermal_json: str, coupled_json: str, t0: float) -> CoupledStepper: ...
    def run(self, inputs: dict[str, NDArray[np.float64]], n_steps: int, output_every: int, reserve_rows: int = 0) -> None: ...
    def take_outputs(self) -> CoupledOutputs: ...
    def temperatures(self) -> NDArray[np.float64]: ...
    def wheel_state(self) -> list[float]: ...
    def energy(self) -> dict[str, float]: ...
    def node_layers(self) -> list[int]: ...
    def node_depths(self) -> NDArray[np.float64]: ...
    def rib_centres(self) -> NDArray[np.float64]: ...
    def energy_residual(self) -> float: ...
    def cell_count(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def inner_air_temperature(self) -> float: ...

@final
class BrushStepper:
    def __new__(cls, params_json: str) -> BrushStepper: ...
    def run(self, inputs: dict[str, NDArray[np.float64]], dt: float) -> dict[str, NDArray[np.float64]]: ...

@final
class MagicFormula:
    def __new__(cls, params_json: str) -> MagicFormula: ...
    def evaluate(
        self, inputs: dict[str, NDArray[np.float64]], limits: bool = True, alpha_star: bool = True
    ) -> tuple[dict[str, NDArray[np.float64]], NDArray[np.uint32]]: ...
    def forces(
        self, inputs: dict[str, NDArray[np.float64]], limits: bool = True, alpha_star: bool = True
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def vertical_force(self, inputs: dict[str, NDArray[np.float64]]) -> NDArray[np.float64]: ...
    def contour(self, gamma: float) -> tuple[float, float]: ...

@final
class MfStepper:
    def __new__(cls, params_json: str, limits: bool = True, alpha_star: bool = True) -> MfStepper: ...
    def step(
        self,
        dt: float,
        fz: float,
        kappa: float,
        alpha: float,
        gamma: float,
        vx: float,
        pressure: float | None = None,
    ) -> dict[str, float]: ...

@type_check_only
class HeatEnergies(TypedDict):
    #: Sliding at the road, J.
    sliding: float
    #: Tread hysteresis (brush), J.
    tread: float

@final
class TireStepper:
    def __new__(cls, thermal_json: str, coupled_json: str, t0: float) -> TireStepper: ...
    def step(self, dt: float, **wheel: float) -> dict[str, float]: ...
    def energy(self) -> dict[str, float]: ...
    def dissipated_energy(self) -> HeatEnergies: ...
    def handed_energy(self) -> HeatEnergies: ...
    def temperatures(self) -> NDArray[np.float64]: ...
    def wheel_state(self) -> list[float]: ...
    def energy_residual(self) -> float: ...
    @property
    def time(self) -> float: ...
    @property
    def thermal_steps(self) -> int: ...

@final
class TirePairStepper:
    def __new__(
        cls, front_thermal_json: str, front_coupled_json: str, rear_thermal_json: str, rear_coupled_json: str, t0: float
    ) -> TirePairStepper: ...
    def step(
        self, dt: float, front: dict[str, float], rear: dict[str, float]
    ) -> tuple[dict[str, float], dict[str, float]]: ...
    def energy(self, tire: str) -> dict[str, float]: ...
    def dissipated_energy(self, tire: str) -> HeatEnergies: ...
    @property
    def time(self) -> float: ...

@final
class Wheels:
    """Both wheels of a MuJoCo bike model: the road's forces into xfrc_applied."""
    def __new__(cls, config_json: str) -> Wheels: ...
    def apply(
        self,
        xpos: NDArray[np.float64],
        xmat: NDArray[np.float64],
        xipos: NDArray[np.float64],
        cvel: NDArray[np.float64],
        subtree_com: NDArray[np.float64],
        qvel: NDArray[np.float64],
        xfrc_applied: NDArray[np.float64],
    ) -> tuple[float, float]: ...

@final
class BikeStepper:
    """A whole bike's forces per step: rider, both coupled tires, drive, brakes, aero."""
    def __new__(
        cls, config_json: str, front_thermal_json: str, front_coupled_json: str, rear_thermal_json: str,
        rear_coupled_json: str, t0: float
    ) -> BikeStepper: ...
    def step(
        self,
        xpos: NDArray[np.float64],
        xmat: NDArray[np.float64],
        xipos: NDArray[np.float64],
        cvel: NDArray[np.float64],
        subtree_com: NDArray[np.float64],
        qpos: NDArray[np.float64],
        qvel: NDArray[np.float64],
        qfrc_applied: NDArray[np.float64],
        xfrc_applied: NDArray[np.float64],
        dt: float,
    ) -> tuple[float, str] | None: ...
    def forces_at_contact_slips(
        self,
        xpos: NDArray[np.float64],
        xmat: NDArray[np.float64],
        xipos: NDArray[np.float64],
        cvel: NDArray[np.float64],
        subtree_com: NDArray[np.float64],
        qvel: NDArray[np.float64],
        xfrc_applied: NDArray[np.float64],
        contact_slips: Sequence[Sequence[float]],
        wheel_torque: float,
    ) -> tuple[tuple[tuple[float, float], tuple[float, float]], tuple[tuple[float, float], tuple[float, float]]]: ...
    def records(self) -> list[NDArray[np.float64]]: ...
    def dissipated_energy(self, tire: str) -> HeatEnergies: ...
    def work(self) -> dict[str, float]: ...
    def timing(self) -> tuple[float, float, float]: ...
    @property
    def time(self) -> float: ...
    @property
    def station(self) -> float: ...
    @property
    def path_length(self) -> float: ...
    @property
    def finished(self) -> bool: ...
