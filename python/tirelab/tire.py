"""Tire parameter sets: YAML files validated on load (pydantic), every number
with a unit and every section with its source."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from . import _core
from . import contract as core
from .errors import ParameterError
from .params import (Angle, Area, Density, Mass, Force, HeatTransfer, Length, ParameterSet, Pressure, Source, Spec, Speed,
                     Stiffness, Temperature, Volume, si_field)
from .units import to_si, unit_hint

#: The layers, from the tread surface inwards, as the core names them.
LAYERS: tuple[str, ...] = tuple(_core.LAYER_NAMES)
#: Lateral cells no wider than this resolve the patch edges (docs/validation.md, grid convergence), m.
DEFAULT_LATERAL_CELL_WIDTH = 4.0e-3
#: The switchable heat-exchange mechanisms: the sections of the core's ThermalConfig that are null when off
#: (`wheel`: the sidewalls, bead seats and rim).
MECHANISMS = ("friction", "strain_energy_loss", "road_conduction", "outside_convection", "inside_convection",
              "radiation", "wheel")


class PropertyTable(Spec):
    """A property against temperature, linearly interpolated, constant beyond the ends."""

    unit: str
    temperature_unit: str = "degC"
    points: list[tuple[float, float]] = Field(min_length=1)

    def to_core(self, si_unit: str) -> core.PropertyTable:
        pts = np.asarray(self.points, dtype=float)
        t = to_si(pts[:, 0], self.temperature_unit, "K").tolist()
        v = to_si(pts[:, 1], self.unit, si_unit).tolist()
        if not all(math.isfinite(x) for x in t + v):
            raise ValueError("points must be finite numbers (in SI)")
        if any(b <= a for a, b in zip(t, t[1:])):
            raise ValueError("temperatures must increase strictly")
        bad = [i for i, x in enumerate(v) if x <= 0]
        if bad:
            raise ValueError(f"values must be positive (point {bad[0]}: {pts[bad[0], 1]:g} {self.unit})")
        return core.PropertyTable(temperature=t, value=v)


#: The SI unit of each property table of a material.
_TABLE_UNITS = {"specific_heat": "J/(kg*K)", "conductivity": "W/(m*K)"}


class MaterialSpec(Spec):
    source: Source
    density: Density
    specific_heat: PropertyTable
    conductivity: PropertyTable

    @field_validator("specific_heat", "conductivity")
    @classmethod
    def _table(cls, table: PropertyTable, info: ValidationInfo) -> PropertyTable:
        """Checked by field, so that an error names the table's full key."""
        try:
            table.to_core(_TABLE_UNITS[info.field_name])
        except ValueError as e:
            raise ValueError(f"{e}{unit_hint(table.temperature_unit, 'K')}") from None
        return table

    def to_core(self) -> core.Material:
        return core.Material(density=self.density, specific_heat=self.specific_heat.to_core(_TABLE_UNITS["specific_heat"]),
                             conductivity=self.conductivity.to_core(_TABLE_UNITS["conductivity"]))


class LayerSpec(Spec):
    thickness: Length
    nodes: int = Field(ge=1, le=50)
    material: str
    #: The layer's in-plane conductivity over its material's (through the
    #: thickness): across the tread and along the circumference (a cord layer
    #: conducts along its cords).
    conductivity_ratio: tuple[Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]] = (1.0, 1.0)


class Geometry(Spec):
    source: Source
    section_width: Length
    aspect_ratio: float = Field(gt=0.2, lt=1.2)
    rim_diameter: Length
    crown_radius: Length
    tread_half_angle: Angle = Field(gt=0.1, lt=1.4)

    @property
    def unloaded_radius(self) -> float:
        return 0.5 * self.rim_diameter + self.aspect_ratio * self.section_width

    @property
    def tread_width(self) -> float:
        """Developed width of the tread band: the crown arc over +-tread_half_angle."""
        return 2.0 * self.crown_radius * self.tread_half_angle

    @model_validator(mode="after")
    def _fits(self):
        if self.crown_radius >= self.unloaded_radius:
            raise ValueError("crown_radius must be smaller than the unloaded radius")
        return self


class Ribs(Spec):
    count: int = Field(default=16, ge=1, le=16)
    relative_widths: list[Annotated[float, Field(gt=0)]] | None = None

    @model_validator(mode="after")
    def _widths(self):
        if self.relative_widths is not None and len(self.relative_widths) != self.count:
            raise ValueError("relative_widths needs one value per rib")
        return self


class Inflation(Spec):
    source: Source
    pressure: Pressure = Field(gt=0, description="gauge pressure set at set_temperature")
    set_temperature: Temperature
    inner_air_volume: Volume
    ambient_pressure: Pressure = Field(default=101325.0, gt=0)


class Window(Spec):
    source: Source
    lower: Temperature
    optimum: Temperature
    upper: Temperature

    @model_validator(mode="after")
    def _ordered(self):
        if not self.lower < self.optimum < self.upper:
            raise ValueError("needs lower < optimum < upper")
        return self


class ContactPatch(Spec):
    source: Source
    model: Literal["toroidal", "map"] = "toroidal"
    stiffness_at_zero_pressure: Stiffness | None = None
    stiffness_per_bar: Stiffness | None = None
    file: str | None = None
    clamp: bool = False

    @model_validator(mode="after")
    def _complete(self):
        if self.model == "toroidal" and (self.stiffness_at_zero_pressure is None or self.stiffness_per_bar is None):
            raise ValueError("the toroidal patch needs stiffness_at_zero_pressure and stiffness_per_bar")
        if self.model == "toroidal" and self.stiffness_at_zero_pressure <= 0:
            raise ValueError("stiffness_at_zero_pressure must be positive")
        if self.model == "map" and not self.file:
            raise ValueError("the map patch needs file: a CSV of footprints")
        return self


class Friction(Spec):
    source: Source
    enabled: bool = True
    share_to_tire: float = Field(ge=0, le=1)


class RollingBranch(Spec):
    """One branch of the rolling-resistance coefficient f = c0 + (c1 + c2 V^2) / p (p gauge)."""

    c0: float = Field(ge=0)
    c1: Annotated[float, si_field("Pa"), Field(ge=0)]
    c2: Annotated[float, si_field("Pa*s^2/m^2"), Field(ge=0)]


class StrainEnergyLoss(Spec):
    source: Source
    enabled: bool = True
    low_speed: RollingBranch
    high_speed: RollingBranch
    #: The speeds between which the high-speed branch takes over (smoothstep).
    blend: tuple[Annotated[float, si_field("m/s"), Field(ge=0)], Annotated[float, si_field("m/s"), Field(ge=0)]]
    min_pressure: Pressure = Field(default=0.5e5, gt=0)
    camber_gain: float = Field(ge=0)
    loss_factor: float = Field(ge=0, le=1)
    stiffness_x: Stiffness
    stiffness_y: Stiffness
    layer_weights: dict[Literal[LAYERS], Annotated[float, Field(ge=0)]]
    #: With the wheel: the share of the whole loss in the sidewalls and beads.
    sidewall_share: float = Field(default=0.0, ge=0, le=1)

    @model_validator(mode="after")
    def _weights(self):
        if sum(self.layer_weights.values()) <= 0:
            raise ValueError("layer_weights must not all be zero")
        if self.stiffness_x <= 0 or self.stiffness_y <= 0:
            raise ValueError("stiffness_x and stiffness_y must be positive")
        if not self.blend[1] > self.blend[0]:
            raise ValueError("blend: the second speed must be above the first")
        return self


class TransientContactSpec(Spec):
    real_contact: float = Field(ge=0, le=1)
    road_effusivity: Annotated[float, si_field("J/(m^2*K*s^0.5)"), Field(gt=0)]


class ConstantRoadSpec(Spec):
    conductance: HeatTransfer


class RoadConduction(Spec):
    """`law: transient_contact` (H_c = real_contact 2 e_eff / sqrt(pi L / v),
    the tread against the road over a passage) or `constant` (H_c =
    conductance), each law's parameters in its own subsection."""

    source: Source
    enabled: bool = True
    law: Literal["transient_contact", "constant"] = "transient_contact"
    transient_contact: TransientContactSpec | None = None
    constant: ConstantRoadSpec | None = None

    @model_validator(mode="after")
    def _law(self):
        if getattr(self, self.law) is None:
            raise ValueError(f"the {self.law} law needs its section '{self.law}'")
        return self


class OutsideConvection(Spec):
    source: Source
    enabled: bool = True
    law: Literal["correlation", "constant"] = "correlation"
    scale: float = Field(default=1.0, ge=0)
    h: HeatTransfer | None = None

    @model_validator(mode="after")
    def _h(self):
        if self.law == "constant" and self.h is None:
            raise ValueError("the constant law needs h")
        return self


class InsideConvection(Spec):
    """h = h0 + (h_ref - h0) * (|v| / v_ref)^exponent."""

    source: Source
    enabled: bool = True
    h0: HeatTransfer
    h_ref: HeatTransfer
    v_ref: Speed
    exponent: float = Field(ge=0, le=2)


class Radiation(Spec):
    """Long-wave radiation of the tread (off the patch) and the sidewalls to
    the road and the surroundings (at the air's temperature)."""

    source: Source
    enabled: bool = True
    emissivity: float = Field(ge=0, le=1)
    road_view_factor: float = Field(ge=0, le=1, description="share of what the surfaces see that is road")


class SidewallSpec(Spec):
    """A sidewall (both the same): from the band's edge to the bead."""

    source: Source
    length: Length = Field(description="meridian length from the band's edge to the bead")
    thickness: Length
    nodes: int = Field(default=24, ge=1, le=200)
    material: str


class RimOutsideConvection(Spec):
    source: Source
    law: Literal["rotating_disc", "constant"] = "rotating_disc"
    scale: float = Field(default=1.0, ge=0)
    h: HeatTransfer | None = None

    @model_validator(mode="after")
    def _h(self):
        if self.law == "constant" and self.h is None:
            raise ValueError("the constant law needs h")
        if self.law == "rotating_disc" and self.h is not None:
            raise ValueError("h: not a key of the rotating_disc law (scale is)")
        return self


class RimSpec(Spec):
    source: Source
    mass: Mass
    specific_heat: Annotated[float, si_field("J/(kg*K)"), Field(gt=0)]
    width: Length = Field(description="the rim well between the beads, facing the inner air")
    outside_area: Area
    outside_convection: RimOutsideConvection
    cavity_convection: InsideConvection
    bead_contact_conductance: HeatTransfer
    bead_seat_width: Length
    brake_share: float = Field(default=0.0, ge=0, le=1)


class WheelSpec(Spec):
    """The heat paths beyond the tread band: sidewalls, bead seats, rim."""

    enabled: bool = True
    sidewall: SidewallSpec
    rim: RimSpec


class HeatExchange(Spec):
    friction: Friction
    strain_energy_loss: StrainEnergyLoss
    road_conduction: RoadConduction
    outside_convection: OutsideConvection
    inside_convection: InsideConvection
    radiation: Radiation


AreaStiffness = Annotated[float, si_field("N/m^3"), Field(ge=0)]
AreaDamping = Annotated[float, si_field("N*s/m^3"), Field(ge=0)]


class GripSpec(Spec):
    """Compound grip factor on the friction coefficients: against the
    temperature of `layer` under the patch, or a WLF-shifted master curve."""

    source: Source
    layer: Literal[LAYERS] = "tread_core"
    law: Literal["table", "wlf"] = "table"
    temperature_unit: str = "degC"
    points: list[tuple[float, float]] | None = None
    c1: float | None = None
    c2: float | None = None
    reference_temperature: Temperature | None = None
    master_curve: list[tuple[float, float]] | None = None

    @model_validator(mode="after")
    def _complete(self):
        need = ("points",) if self.law == "table" else ("c1", "c2", "reference_temperature", "master_curve")
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(f"law '{self.law}' needs {', '.join(missing)}")
        table = self.points if self.law == "table" else self.master_curve
        if not table:
            raise ValueError(f"law '{self.law}' needs at least one point in {need[0] if self.law == 'table' else 'master_curve'}")
        try:
            self.to_core()  # the temperature unit, now rather than when a run starts
        except ValueError as e:
            raise ValueError(f"{e}{unit_hint(self.temperature_unit, 'K')}") from None
        return self

    def to_core(self) -> core.GripTable | core.GripWlf:
        if self.law == "table":
            pts = np.asarray(self.points, dtype=float)
            return core.GripTable(temperature=to_si(pts[:, 0], self.temperature_unit, "K").tolist(),
                                  factor=pts[:, 1].tolist())
        pts = np.asarray(self.master_curve, dtype=float)
        return core.GripWlf(c1=self.c1, c2=self.c2, t_ref=self.reference_temperature,
                            log_speed=pts[:, 0].tolist(), factor=pts[:, 1].tolist())


class ViscoElasticSpec(Spec):
    """Standard linear solid per unit patch area: k1 in parallel with k2 + eta."""

    k1: AreaStiffness
    k2: AreaStiffness = 0.0
    eta: AreaDamping = 0.0

    def to_core(self) -> core.ViscoElastic:
        return core.ViscoElastic(k1=self.k1, k2=self.k2, eta=self.eta)


class FrictionLawSpec(Spec):
    mu_static: Annotated[float, Field(gt=0)]
    mu_coulomb: Annotated[float, Field(gt=0)]
    v_stribeck: Speed

    def to_core(self) -> core.FrictionLaw:
        return core.FrictionLaw(mu_static=self.mu_static, mu_coulomb=self.mu_coulomb, v_stribeck=self.v_stribeck)


class TextureSpec(Spec):
    """Road macrotexture: generated from a mean profile depth, or a measured profile file."""

    source: Source
    mean_profile_depth: Annotated[float, si_field("m"), Field(gt=0)] | None = None
    file: str | None = None
    wavelength: Length = 0.01
    seed: int = 1

    @model_validator(mode="after")
    def _one(self):
        if (self.mean_profile_depth is None) == (self.file is None):
            raise ValueError("give either mean_profile_depth or file")
        return self


class BrushSpec(Spec):
    source: Source
    #: "magic_formula": the slip, cornering and camber stiffnesses of the
    #: tire's Magic Formula set on the patch of each step (the bristle laws
    #: give only their shape: k2/k1 and eta/k2); "bristles": as given.
    stiffness_from: Literal["magic_formula", "bristles"] = "bristles"
    bristles: Annotated[int, Field(ge=4, le=10000)] = 100
    rows: Annotated[int, Field(ge=1, le=64)] = 1
    longitudinal: ViscoElasticSpec
    lateral: ViscoElasticSpec
    friction_x: FrictionLawSpec
    friction_y: FrictionLawSpec
    pressure_exponent: Annotated[float, Field(ge=1)] = 2.0
    #: 1 - eps of the camber spin slip (stiffness_from: bristles; else set
    #: from the Magic Formula's camber stiffness at each step).
    camber_spin_factor: Annotated[float, Field(ge=0, le=1)] | None = None
    vertical: ViscoElasticSpec | None = None
    texture: TextureSpec | None = None

    @model_validator(mode="after")
    def _spin_factor_owner(self):
        if self.stiffness_from == "magic_formula" and self.camber_spin_factor is not None:
            raise ValueError("camber_spin_factor: set from the Magic Formula's camber stiffness with "
                             "stiffness_from: magic_formula; leave it out")
        return self


class MechanicsSpec(Spec):
    source: Source
    magic_formula: str
    brush: BrushSpec | None = None
    grip: GripSpec | None = None


class CharacterizationSpec(Spec):
    """What a laser characterization identified (`tirelab characterize`):
    the values at the sample's temperature and the covariance of their
    natural logs, for carrying the fit's uncertainty forward."""

    source: Source
    temperature: Temperature
    level: float = Field(gt=0, lt=1)
    #: `material.property`: conductivity, heat_capacity, or where a test could not
    #: separate them, effusivity (both scaled alike) or diffusivity (k up as rho c down).
    parameters: list[str]
    values: list[Annotated[float, Field(gt=0)]]
    log_covariance: list[list[float]]
    not_identified: list[str] = []

    @model_validator(mode="after")
    def _shape(self):
        n = len(self.parameters)
        if len(self.values) != n:
            raise ValueError(f"values: {len(self.values)} for {n} parameters")
        c = np.asarray(self.log_covariance, float).reshape(-1) if self.log_covariance else np.zeros(0)
        if c.size != n * n or any(len(row) != n for row in self.log_covariance):
            raise ValueError(f"log_covariance must be {n} x {n}")
        c = c.reshape(n, n)
        if not np.allclose(c, c.T, rtol=1e-9, atol=0) or (n and np.linalg.eigvalsh(c).min() < -1e-12 * max(1e-300, np.abs(c).max())):
            raise ValueError("log_covariance must be symmetric and positive semi-definite")
        for name in self.parameters:
            if name.partition(".")[2] not in ("conductivity", "heat_capacity", "effusivity", "diffusivity"):
                raise ValueError(f"parameter '{name}': expected material.conductivity, .heat_capacity, .effusivity "
                                 "or .diffusivity")
        return self


class TireSpec(Spec):
    name: str
    description: str
    position: Literal["front", "rear"]
    geometry: Geometry
    materials: dict[str, MaterialSpec]
    layers: dict[str, LayerSpec]
    ribs: Ribs = Ribs()
    inflation: Inflation
    window: Window
    contact_patch: ContactPatch
    heat_exchange: HeatExchange
    wheel: WheelSpec | None = None
    mechanics: MechanicsSpec | None = None
    characterization: CharacterizationSpec | None = None

    @model_validator(mode="after")
    def _layers(self):
        if tuple(self.layers) != LAYERS:
            raise ValueError(f"layers must be, in this order: {', '.join(LAYERS)}")
        for name, layer in self.layers.items():
            if layer.material not in self.materials:
                raise ValueError(f"layer {name} uses unknown material '{layer.material}'")
        for name in self.characterization.parameters if self.characterization else []:
            if name.partition(".")[0] not in self.materials:
                raise ValueError(f"characterization: parameter '{name}' names no material of the tire")
        if self.wheel is not None and self.wheel.enabled and self.wheel.sidewall.material not in self.materials:
            raise ValueError(f"wheel.sidewall uses unknown material '{self.wheel.sidewall.material}'")
        return self


class Tire(ParameterSet):
    """A validated tire parameter set.

    >>> rear = Tire.load("rear_180_55_ZR17")
    >>> softer = rear.override({"heat_exchange.road_conduction.transient_contact.real_contact": 0.2})
    """

    KIND, FOLDER = "tire", "tires"
    SPEC = TireSpec

    def __init__(self, raw: dict, where: str = "<dict>", folder: Path | None = None):
        super().__init__(raw, where, folder)
        self.footprints = None
        self._layers_core = None
        if self.spec.contact_patch.model == "map":
            from .footprints import FootprintMap

            path = Path(self.spec.contact_patch.file)
            self.footprints = FootprintMap.read(path if path.is_absolute() else self.folder / path)

    @property
    def name(self) -> str:
        return self.spec.name

    def without(self, *mechanisms: str) -> "Tire":
        """A copy with heat-exchange mechanisms switched off."""
        for m in mechanisms:
            if m not in MECHANISMS:
                raise ParameterError(f"unknown mechanism '{m}'; known: {', '.join(MECHANISMS)}")
        return self.override({("wheel.enabled" if m == "wheel" else f"heat_exchange.{m}.enabled"): False
                              for m in mechanisms if m != "wheel" or self.spec.wheel is not None})

    def rib_widths(self, ribs: int | None = None) -> list[float]:
        r = self.spec.ribs
        n = r.count if ribs is None else ribs
        if not 1 <= n <= 16:
            raise ParameterError(f"ribs = {n}: a tire has 1 to 16 ribs")
        rel = r.relative_widths if (r.relative_widths and n == r.count) else [1.0] * n
        w = self.spec.geometry.tread_width
        return [w * x / sum(rel) for x in rel]

    def core_config(self, *, ribs: int | None, sectors: int, dt: float, initial_temperature: float,
                    initial_air_temperature: float, fixed_inner_air: bool = False,
                    lateral_cell_width: float | None = None, infrared: float | None = None,
                    probe: float | None = None) -> core.ThermalConfig:
        """The model description the Rust core reads (SI), as its typed model.
        Each rib is computed on lateral cells no wider than
        `lateral_cell_width` (m; default DEFAULT_LATERAL_CELL_WIDTH) and
        reported as their average; `infrared`: an infrared sensor's spot, this
        angle (rad) behind the patch (None: none); `probe`: a needle probe's
        depth (m; None: none)."""
        cell = DEFAULT_LATERAL_CELL_WIDTH if lateral_cell_width is None else float(lateral_cell_width)
        if not (cell > 0 and math.isfinite(cell)):
            raise ParameterError(f"lateral_cell_width = {cell}: must be positive")
        with core.reported(self.where):
            return self._core_config(ribs, sectors, dt, initial_temperature, initial_air_temperature, fixed_inner_air,
                                     cell, infrared, probe)

    def _core_config(self, ribs, sectors, dt, initial_temperature, initial_air_temperature,
                     fixed_inner_air, lateral_cell_width, infrared, probe) -> core.ThermalConfig:
        s, g, he = self.spec, self.spec.geometry, self.spec.heat_exchange
        patch: core.ToroidalPatch | core.MapPatch
        if s.contact_patch.model == "map":
            patch = self.footprints.to_core(clamp=s.contact_patch.clamp)
        else:
            patch = core.ToroidalPatch(kz0=s.contact_patch.stiffness_at_zero_pressure,
                                       kz_per_pa=s.contact_patch.stiffness_per_bar / 1e5)
        if self._layers_core is None:  # unit conversion of the tables, once per tire
            self._layers_core = [
                core.Layer(name=n, thickness=l.thickness, nodes=l.nodes, material=s.materials[l.material].to_core(),
                           conductivity_ratio=list(l.conductivity_ratio))
                for n, l in s.layers.items()
            ]
        sel, inside, outside = he.strain_energy_loss, he.inside_convection, he.outside_convection
        return core.ThermalConfig(
            geometry=core.Geometry(unloaded_radius=g.unloaded_radius, crown_radius=g.crown_radius,
                                   tread_width=g.tread_width),
            layers=self._layers_core,
            rib_widths=self.rib_widths(ribs),
            lateral_cell_width=lateral_cell_width,
            sectors=sectors,
            dt=dt,
            patch=patch,
            friction=core.Friction(share_to_tire=he.friction.share_to_tire) if he.friction.enabled else None,
            strain_energy_loss=core.StrainEnergyLoss(
                low_speed=core.RollingBranch(c0=sel.low_speed.c0, c1=sel.low_speed.c1, c2=sel.low_speed.c2),
                high_speed=core.RollingBranch(c0=sel.high_speed.c0, c1=sel.high_speed.c1, c2=sel.high_speed.c2),
                blend_from=sel.blend[0], blend_to=sel.blend[1], min_pressure=sel.min_pressure,
                camber_gain=sel.camber_gain, loss_factor=sel.loss_factor, stiffness_x=sel.stiffness_x,
                stiffness_y=sel.stiffness_y, layer_weights=[sel.layer_weights.get(n, 0.0) for n in LAYERS],
                sidewall_share=sel.sidewall_share,
            ) if sel.enabled else None,
            road_conduction=self._road_core(),
            outside_convection=(
                (core.ConstantConvection(h=outside.h) if outside.law == "constant"
                 else core.CorrelationConvection(scale=outside.scale))
                if outside.enabled else None
            ),
            inside_convection=core.InsideConvection(
                h0=inside.h0, h1=(inside.h_ref - inside.h0) / inside.v_ref ** inside.exponent, exponent=inside.exponent,
            ) if inside.enabled else None,
            radiation=core.Radiation(emissivity=he.radiation.emissivity, road_view_factor=he.radiation.road_view_factor)
            if he.radiation.enabled else None,
            inner_air=core.InnerAir(
                volume=s.inflation.inner_air_volume,
                set_pressure_abs=s.inflation.pressure + s.inflation.ambient_pressure,
                set_temperature=s.inflation.set_temperature,
                ambient_pressure=s.inflation.ambient_pressure,
                fixed_temperature=fixed_inner_air,
            ),
            wheel=self._wheel_core(),
            blanket=None,
            infrared=None if infrared is None else core.InfraredSensor(angle=infrared),
            probe=None if probe is None else core.NeedleProbe(depth=probe),
            initial_temperature=initial_temperature,
            initial_air_temperature=initial_air_temperature,
            initial_field=None,
            initial_wheel=None,
        )

    def _road_core(self):
        road = self.spec.heat_exchange.road_conduction
        if not road.enabled:
            return None
        if road.law == "constant":
            return core.ConstantRoadConduction(conductance=road.constant.conductance)
        c = road.transient_contact
        return core.TransientContact(real_contact=c.real_contact, road_effusivity=c.road_effusivity)

    def _wheel_core(self) -> core.ThermalWheel | None:
        w, g = self.spec.wheel, self.spec.geometry
        if w is None or not w.enabled:
            return None
        side, rim = w.sidewall, w.rim
        bead = 0.5 * g.rim_diameter
        cav, out = rim.cavity_convection, rim.outside_convection
        return core.ThermalWheel(
            sidewall=core.Sidewall(
                length=side.length, thickness=side.thickness, nodes=side.nodes,
                material=self.spec.materials[side.material].to_core(),
                # The band's edge: the crown arc's end, tread_half_angle from the crown.
                edge_radius=g.unloaded_radius - g.crown_radius * (1.0 - math.cos(g.tread_half_angle)),
                bead_radius=bead),
            rim=core.Rim(
                mass=rim.mass, specific_heat=rim.specific_heat, radius=bead, outside_area=rim.outside_area,
                cavity_area=2.0 * math.pi * bead * rim.width,
                outside_convection=(core.ConstantConvection(h=out.h) if out.law == "constant"
                                    else core.RotatingDiscConvection(scale=out.scale)),
                cavity_convection=core.InsideConvection(
                    h0=cav.h0, h1=(cav.h_ref - cav.h0) / cav.v_ref ** cav.exponent, exponent=cav.exponent),
                bead_contact_conductance=rim.bead_contact_conductance, bead_seat_width=rim.bead_seat_width,
                brake_share=rim.brake_share))

    def describe(self) -> dict:
        """The parameter set as read (units as written), plus derived sizes."""
        g = self.spec.geometry
        out = copy.deepcopy(self.raw)
        out["derived"] = {
            "unloaded_radius": f"{g.unloaded_radius * 1e3:.1f} mm",
            "tread_width (developed)": f"{g.tread_width * 1e3:.1f} mm",
            "total thickness": f"{sum(l.thickness for l in self.spec.layers.values()) * 1e3:.2f} mm",
            "max lean on tread": f"{math.degrees(g.tread_half_angle):.1f} deg",
        }
        return out

    def __repr__(self) -> str:
        return f"Tire({self.name!r})"
