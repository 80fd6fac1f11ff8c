"""The laser experiment as data: its YAML (laser, faces, cameras and their
measurement files, grid, fit), the tire's laminate under the spot with its
properties at the sample's temperature, and the forward model (the Rust
core's `characterization::experiment`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from .. import _core
from .. import contract as core
from ..errors import ParameterError
from ..params import HeatTransfer, Length, Source, Spec, Temperature, format_errors, read_yaml, si_field
from ..tire import Tire

#: The properties a fit can identify, per material: the conductivity through
#: the layer, W/(m K), and the volumetric heat capacity rho c, J/(m^3 K).
PROPERTIES = ("conductivity", "heat_capacity")
#: What a test may determine when it cannot separate them: the effusivity
#: sqrt(k rho c) (both scaled alike) and the diffusivity k / (rho c) (k up
#: as rho c down), as the exponents of the factors on k and rho c.
COMBINATIONS = {"effusivity": (1.0, 1.0), "diffusivity": (0.5, -0.5)}
EXPONENTS = {"conductivity": (1.0, 0.0), "heat_capacity": (0.0, 1.0), **COMBINATIONS}
UNITS = {"conductivity": "W/(m*K)", "heat_capacity": "J/(m^3*K)", "effusivity": "W*s^0.5/(m^2*K)",
         "diffusivity": "m^2/s"}


def factors_of(logs: dict[tuple[str, str], float]) -> dict[tuple[str, str], float]:
    """The factors on each (material, conductivity or heat_capacity) of
    parameters given as (material, property) -> ln(value / base value)."""
    total: dict[tuple[str, str], float] = {}
    for (material, prop), z in logs.items():
        for name, w in zip(PROPERTIES, EXPONENTS[prop]):
            total[(material, name)] = total.get((material, name), 0.0) + w * z
    return {key: math.exp(z) for key, z in total.items()}

Power = Annotated[float, si_field("W"), Field(gt=0)]
Time = Annotated[float, si_field("s"), Field(ge=0)]
Duration = Annotated[float, si_field("s"), Field(gt=0)]


class LaserSpec(Spec):
    #: Emitted; the tread absorbs `absorptivity` of it.
    power: Power
    absorptivity: float = Field(gt=0, le=1)
    #: The 1/e^2 radius of a Gaussian beam, the radius of a top-hat one.
    radius: Length
    profile: Literal["gaussian", "top_hat"] = "gaussian"
    #: When it is switched on and off (YAML reads the keys `on` and `off` as booleans).
    start: Time = 0.0
    stop: Duration

    @model_validator(mode="after")
    def _order(self):
        if self.stop <= self.start:
            raise ValueError(f"stop ({self.stop:g} s) must come after start ({self.start:g} s)")
        return self


class FaceSpec(Spec):
    convection: HeatTransfer
    emissivity: float = Field(ge=0, le=1)
    #: Default: the sample's temperature.
    ambient: Temperature | None = None


class FacesSpec(Spec):
    outer: FaceSpec
    inner: FaceSpec


class CameraSpec(Spec):
    face: Literal["outer", "inner"]
    #: A CSV of temperature histories at points, or a NetCDF of frames
    #: (relative to the experiment file's folder).
    file: str
    #: Standard deviation of its noise (default: estimated from the fit's residuals).
    noise: Annotated[float, si_field("K"), Field(gt=0)] | None = None
    #: Of a frame file: only pixels within this distance of the spot, and every n-th along x and y.
    max_radius: Length | None = None
    pixel_stride: int = Field(1, ge=1)


class GridSpec(Spec):
    #: Half the side of the modelled square (the far edges adiabatic).
    half_width: Length = 0.04
    #: In-plane cells this wide out to `fine_radius` (default: the farthest
    #: pixel, at least twice the spot's radius), then growing by
    #: `in_plane_growth` out to the half width.
    in_plane_cell: Length = 0.5e-3
    fine_radius: Length | None = None
    in_plane_growth: float = Field(1.2, ge=1, le=1.5)
    #: Cells through the laminate: this thin at the tread surface, growing
    #: by `depth_growth` inwards up to `max_cell_depth` (the laser's heat
    #: enters at the surface: the steepest gradients are there).
    surface_cell_depth: Length = 0.05e-3
    depth_growth: float = Field(1.3, ge=1, le=2)
    max_cell_depth: Length = 0.4e-3
    dt: Duration = 0.25

    def edges(self, fine_radius: float) -> list[float]:
        """The in-plane cell edges from the spot's centre to the half width, m."""
        fine = min(self.fine_radius or fine_radius, self.half_width)
        n = max(1, round(fine / self.in_plane_cell))
        e = list(np.linspace(0.0, fine, n + 1))
        w = fine / n
        while e[-1] < self.half_width - 1e-12:
            w *= self.in_plane_growth
            # the last cell is stretched rather than left a sliver
            e.append(self.half_width if e[-1] + 1.5 * w >= self.half_width else e[-1] + w)
        if len(e) - 1 > 400:
            raise ValueError(f"{len(e) - 1} in-plane cells (at most 400): widen grid.in_plane_cell")
        return [float(x) for x in e]


class FitSpec(Spec):
    #: `material.property` (conductivity, heat_capacity); default: both of every material of the laminate.
    parameters: list[str] | None = None
    #: Each parameter within the base value divided and multiplied by this.
    bounds: float = Field(5.0, gt=1)
    #: Local fits from spread starting points (1: from the base tire only).
    starts: int = Field(1, ge=1, le=64)
    #: Confidence level of the intervals.
    level: float = Field(0.95, gt=0, lt=1)
    #: A parameter whose standard deviation is above this share of its value is not identified.
    max_relative_uncertainty: float = Field(0.1, gt=0)


class ExperimentSpec(Spec):
    name: str
    source: Source
    #: The sample's temperature at the start (the properties are identified at it).
    temperature: Temperature
    laser: LaserSpec
    #: End of the run (the last frame at or before it).
    duration: Duration
    faces: FacesSpec
    cameras: dict[str, CameraSpec] = Field(min_length=1)
    grid: GridSpec = GridSpec()
    fit: FitSpec = FitSpec()

    @model_validator(mode="after")
    def _spot(self):
        if self.laser.start >= self.duration:
            raise ValueError(f"laser.start {self.laser.start:g} s: the laser switches on after the record ends "
                             f"(duration {self.duration:g} s)")
        if self.laser.radius >= self.grid.half_width:
            raise ValueError(f"laser.radius {self.laser.radius * 1e3:g} mm: the spot is larger than the sample "
                             f"(grid.half_width {self.grid.half_width * 1e3:g} mm)")
        return self


@dataclass(frozen=True)
class Layer:
    """A layer of the laminate: its tire layer, material, thickness (m),
    cells, through conductivity (W/(m K)), volumetric heat capacity
    (J/(m^3 K)) and in-plane conductivity ratios (across, along)."""

    name: str
    material: str
    thickness: float
    cells: int
    conductivity: float
    heat_capacity: float
    conductivity_ratio: tuple[float, float]


def at_temperature(table, si_unit: str, temperature: float) -> float:
    """A property table's value at `temperature` (K): linear, constant beyond the ends, as the core reads it."""
    t = table.to_core(si_unit)
    return float(np.interp(temperature, t.temperature, t.value))


def laminate(tire: Tire, temperature: float, grid: GridSpec) -> list[Layer]:
    """The tire's six layers under the spot, tread surface first, with
    their materials' properties at `temperature` (K), cut into the cells of
    `grid` (`graded`)."""
    spec = tire.spec
    layers = []
    for name, layer in spec.layers.items():
        m = spec.materials[layer.material]
        k = at_temperature(m.conductivity, "W/(m*K)", temperature)
        c = at_temperature(m.specific_heat, "J/(kg*K)", temperature)
        layers.append(Layer(name, layer.material, layer.thickness, 1, k, m.density * c,
                            tuple(float(r) for r in layer.conductivity_ratio)))
    return graded(layers, grid)


def graded(layers: list[Layer], grid: GridSpec) -> list[Layer]:
    """The layers cut into cells: `surface_cell_depth` thin at the tread
    surface, each the one before times `depth_growth`, at most
    `max_cell_depth` (a Layer per run of equal cells)."""
    out: list[Layer] = []
    size = grid.surface_cell_depth
    for layer in layers:
        left = layer.thickness
        while left > 1e-12:
            if size >= grid.max_cell_depth or size * grid.depth_growth >= left:
                # the rest in equal cells no thicker than the size reached
                n = max(1, math.ceil(left / min(size, grid.max_cell_depth) - 1e-9))
                out.append(replace(layer, thickness=left, cells=n))
                size = min(size * grid.depth_growth ** n, grid.max_cell_depth)
                break
            out.append(replace(layer, thickness=size, cells=1))
            left -= size
            size = min(size * grid.depth_growth, grid.max_cell_depth)
    return out


class Experiment:
    """A laser experiment read from its YAML, with its cameras' measurements.

    >>> e = Experiment.load("laser_test.yaml")
    >>> frames = e.simulate(Tire.load("rear_180_55_ZR17"))
    """

    def __init__(self, spec: ExperimentSpec, where: str = "<dict>", folder: Path | None = None,
                 measurements: dict | None = None):
        self.spec = spec
        self.where = where
        self.folder = folder or Path.cwd()
        self._measurements = measurements

    @classmethod
    def from_dict(cls, raw: dict, where: str = "<dict>", folder: Path | None = None) -> "Experiment":
        try:
            spec = ExperimentSpec.model_validate(raw)
        except ValidationError as e:
            raise ParameterError(format_errors(e, where)) from None
        return cls(spec, where, folder)

    @classmethod
    def load(cls, path: str | Path) -> "Experiment":
        path = Path(path)
        if not path.exists():
            raise ParameterError(f"{path}: no such experiment file")
        return cls.from_dict(read_yaml(path, "experiment"), str(path), path.parent)

    @property
    def measurements(self) -> dict:
        """Each camera's Measurement (read on first use), by camera name."""
        if self._measurements is None:
            from .measurements import read_measurement

            self._measurements = {}
            for name, cam in self.spec.cameras.items():
                path = Path(cam.file)
                path = path if path.is_absolute() else self.folder / path
                if not path.exists():
                    raise ParameterError(f"{self.where}: cameras.{name}.file: no such measurement file {path}")
                m = read_measurement(path, max_radius=cam.max_radius, stride=cam.pixel_stride)
                late = m.times[m.times > self.spec.duration + 1e-9]
                if late.size:
                    raise ParameterError(f"{path}: row at t = {late[0]:g} s is after the experiment's end "
                                         f"({self.where}: duration {self.spec.duration:g} s)")
                if np.any(np.abs(m.pixels) > self.spec.grid.half_width):
                    raise ParameterError(f"{path}: pixels beyond {self.spec.grid.half_width * 1e3:g} mm of the spot "
                                         f"are off the modelled sample ({self.where}: grid.half_width)")
                self._measurements[name] = m
        return self._measurements

    def refined(self, factor: float = 2) -> "Experiment":
        """The same experiment on a grid `factor` times as fine in every
        direction and in time (the growth rates their `factor`-th roots; a
        factor under 1 coarsens)."""
        g = self.spec.grid
        grid = g.model_copy(update={
            "in_plane_cell": g.in_plane_cell / factor, "in_plane_growth": g.in_plane_growth ** (1 / factor),
            "surface_cell_depth": g.surface_cell_depth / factor, "depth_growth": g.depth_growth ** (1 / factor),
            "max_cell_depth": g.max_cell_depth / factor, "dt": g.dt / factor})
        return Experiment(self.spec.model_copy(update={"grid": grid}), self.where, self.folder, self._measurements)

    def with_measurements(self, measurements: dict) -> "Experiment":
        """The same experiment seeing other measurements (by camera name)."""
        return Experiment(self.spec, self.where, self.folder, measurements)

    def laminate(self, tire: Tire) -> list[Layer]:
        return laminate(tire, self.spec.temperature, self.spec.grid)

    def config(self, layers: list[Layer], cameras: dict[str, tuple[np.ndarray, np.ndarray]],
               dt: float | None = None) -> core.ExperimentConfig:
        """The core's description of the run: `cameras` maps a camera name
        to its frame times (s) and pixel positions ((n, 2), m: along x the
        circumference, y across)."""
        s = self.spec
        ambient = lambda f: s.temperature if f.ambient is None else f.ambient  # noqa: E731
        faces = {k: core.FaceExchange(convection=f.convection, emissivity=f.emissivity, ambient=ambient(f))
                 for k, f in (("outer", s.faces.outer), ("inner", s.faces.inner))}
        return core.ExperimentConfig(
            layers=[core.ExperimentLayer(name=l.name, thickness=l.thickness, heat_capacity=l.heat_capacity,
                                         conductivity=l.conductivity, conductivity_ratio=list(l.conductivity_ratio),
                                         cells=l.cells) for l in layers],
            in_plane_edges=self.edges(cameras),
            laser=core.Laser(power=s.laser.power, absorptivity=s.laser.absorptivity, radius=s.laser.radius,
                             profile=s.laser.profile, on=s.laser.start, off=s.laser.stop),
            outer=faces["outer"], inner=faces["inner"], initial_temperature=s.temperature,
            dt=s.grid.dt if dt is None else dt, duration=s.duration,
            cameras=[core.Camera(face=s.cameras[name].face, pixels=[core.Pixel(x=float(x), y=float(y)) for x, y in px],
                                 times=[float(t) for t in times]) for name, (times, px) in cameras.items()])

    def edges(self, cameras: dict[str, tuple[np.ndarray, np.ndarray]]) -> list[float]:
        """The in-plane cell edges: fine out to the farthest pixel (at least twice the spot's radius)."""
        far = max([float(np.abs(px).max()) for _, px in cameras.values() if len(px)] + [2.0 * self.spec.laser.radius])
        try:
            return self.spec.grid.edges(far)
        except ValueError as e:
            raise ParameterError(f"{self.where}: grid: {e}") from None

    def run(self, layers: list[Layer], cameras: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
            dt: float | None = None) -> dict[str, np.ndarray]:
        """Each camera's (frames, pixels) face temperatures, K, for the
        laminate `layers`; by default at the measured frame times and pixels."""
        if cameras is None:
            cameras = {n: (m.times, m.pixels) for n, m in self.measurements.items()}
        with core.reported(self.where):
            cfg = self.config(layers, cameras, dt)
        try:
            frames = _core.laser_experiment(cfg.to_json())
        except ValueError as e:
            raise ParameterError(f"{self.where}: {e}") from None
        return dict(zip(cameras, frames))

    def simulate(self, tire: Tire, **kw) -> dict[str, np.ndarray]:
        """`run` on the tire's laminate."""
        return self.run(self.laminate(tire), **kw)


def scaled(layers: list[Layer], factors: dict[tuple[str, str], float]) -> list[Layer]:
    """The laminate with each (material, property) multiplied by its factor."""
    return [replace(l, **{p: getattr(l, p) * factors.get((l.material, p), 1.0) for p in PROPERTIES}) for l in layers]
