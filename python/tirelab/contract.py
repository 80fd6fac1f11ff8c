"""The Python side of the contract with the Rust core.

Everything the package sends to `tirelab._core` is built from the typed
models below, which mirror the structures the core deserializes
(`tirelab_core::thermal::{config, material}`, `geometry`, `patch`,
`mechanics::{brush, mf}`, `coupled`):
the same field names, every field given, a switchable section `None` (sent
as `null`) when off. The core refuses unknown and missing keys, naming the
dotted key path (`config.frictionn: unknown field`), and exports its
structures as JSON Schema (`_core.config_schema()`);
`tests/test_contract.py` proves that these models send exactly the fields,
nullable sections and variants the core accepts.

The Magic Formula coefficients are the one structure built here from the
core's schema (their names and defaults are those of a `.tir` file, as the
core defines them). Input channel and output names come from the core too
(`INPUT_CHANNELS`, `_core.ENERGY_TERMS`, `_core.TIRE_OUTPUTS`, ...).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model

from . import _core
from .errors import ParameterError

#: The input channels of the thermal and coupled models, as the core names them
#: (a series also has the time `t`).
INPUT_CHANNELS: tuple[str, ...] = tuple(_core.INPUT_CHANNELS)
#: The core's JSON Schema of each configuration it reads, by type name.
SCHEMAS: dict[str, dict] = json.loads(_core.config_schema())


class CoreModel(BaseModel):
    """A structure of the core: no unknown fields, every field sent."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False,
                              json_schema_serialization_defaults_required=True)

    def to_json(self) -> str:
        """The JSON text the core reads."""
        return self.model_dump_json()


# -- thermal model (tirelab_core::thermal::config, material; geometry, patch) ----------------------------------------

class PropertyTable(CoreModel):
    temperature: list[float]
    value: list[float]


class Material(CoreModel):
    density: float
    specific_heat: PropertyTable
    conductivity: PropertyTable


class Layer(CoreModel):
    name: str
    thickness: float
    nodes: Annotated[int, Field(ge=0)]
    material: Material
    #: In-plane conductivity over the material's: lateral, circumferential.
    conductivity_ratio: Annotated[list[float], Field(min_length=2, max_length=2)]


class Geometry(CoreModel):
    unloaded_radius: float
    crown_radius: float
    tread_width: float


class ToroidalPatch(CoreModel):
    model: Literal["toroidal"] = "toroidal"
    kz0: float
    kz_per_pa: float


class MapPatch(CoreModel):
    """Footprints on a full grid Fz x p_gauge x camber, values flattened with camber fastest."""

    model: Literal["map"] = "map"
    fz: list[float]
    pressure: list[float]
    camber: list[float]
    length: list[float]
    width: list[float]
    area: list[float]
    y_centre: list[float]
    clamp: bool


Patch = Annotated[Union[ToroidalPatch, MapPatch], Field(discriminator="model")]


class Friction(CoreModel):
    share_to_tire: float


class RollingBranch(CoreModel):
    """f = c0 + (c1 + c2 v^2) / p_gauge (SI)."""

    c0: float
    c1: float
    c2: float


class StrainEnergyLoss(CoreModel):
    low_speed: RollingBranch
    high_speed: RollingBranch
    blend_from: float
    blend_to: float
    min_pressure: float
    camber_gain: float
    loss_factor: float
    stiffness_x: float
    stiffness_y: float
    #: One weight per layer, in the order of `_core.LAYER_NAMES`.
    layer_weights: Annotated[list[float], Field(min_length=6, max_length=6)]
    sidewall_share: float


class ConstantRoadConduction(CoreModel):
    law: Literal["constant"] = "constant"
    conductance: float


class TransientContact(CoreModel):
    law: Literal["transient_contact"] = "transient_contact"
    real_contact: float
    road_effusivity: float


RoadConduction = Annotated[Union[ConstantRoadConduction, TransientContact], Field(discriminator="law")]


class ConstantConvection(CoreModel):
    law: Literal["constant"] = "constant"
    h: float


class CorrelationConvection(CoreModel):
    law: Literal["correlation"] = "correlation"
    scale: float


OutsideConvection = Annotated[Union[ConstantConvection, CorrelationConvection], Field(discriminator="law")]


class InsideConvection(CoreModel):
    """h = h0 + h1 |v|^exponent."""

    h0: float
    h1: float
    exponent: float


class InnerAir(CoreModel):
    volume: float
    set_pressure_abs: float
    set_temperature: float
    ambient_pressure: float
    fixed_temperature: bool


class Sidewall(CoreModel):
    length: float
    thickness: float
    nodes: Annotated[int, Field(ge=0)]
    material: Material
    edge_radius: float
    bead_radius: float


class RotatingDiscConvection(CoreModel):
    law: Literal["rotating_disc"] = "rotating_disc"
    scale: float


RimConvection = Annotated[Union[ConstantConvection, RotatingDiscConvection], Field(discriminator="law")]


class Rim(CoreModel):
    mass: float
    specific_heat: float
    radius: float
    outside_area: float
    cavity_area: float
    outside_convection: RimConvection
    cavity_convection: InsideConvection
    bead_contact_conductance: float
    bead_seat_width: float
    brake_share: float


class ThermalWheel(CoreModel):
    sidewall: Sidewall
    rim: Rim


class Radiation(CoreModel):
    emissivity: float
    road_view_factor: float


class Blanket(CoreModel):
    temperature: float
    conductance: float


class InfraredSensor(CoreModel):
    angle: float


class NeedleProbe(CoreModel):
    depth: float


class ThermalConfig(CoreModel):
    """tirelab_core::ThermalConfig. The switchable sections have no default:
    each is given, `None` when off."""

    geometry: Geometry
    layers: list[Layer]
    rib_widths: list[float]
    lateral_cell_width: float
    sectors: Annotated[int, Field(ge=0)]
    dt: float
    patch: Patch
    friction: Friction | None
    strain_energy_loss: StrainEnergyLoss | None
    road_conduction: RoadConduction | None
    outside_convection: OutsideConvection | None
    inside_convection: InsideConvection | None
    #: Radiation of the tread and sidewalls; None: off.
    radiation: Radiation | None
    inner_air: InnerAir
    #: The sidewalls, bead seats and rim; None: the band's edges adiabatic, no rim.
    wheel: ThermalWheel | None
    #: A tire warmer over the tread and sidewalls; None: the tire in the air.
    blanket: Blanket | None
    #: An infrared sensor (its spot's angle behind the patch); None: no infrared channels.
    infrared: InfraredSensor | None
    #: A needle probe (its tip's depth); None: no probe channels.
    probe: NeedleProbe | None
    initial_temperature: float
    initial_air_temperature: float
    #: Temperatures, K, ordered (rib, sector, node); None: all at initial_temperature.
    initial_field: list[float] | None
    #: The wheel's temperatures, K (sidewall cells left then right from the band's edge, the rim); None: uniform.
    initial_wheel: list[float] | None


# -- brush model (tirelab_core::brush) -----------------------------------------------------------------

class ViscoElastic(CoreModel):
    k1: float
    k2: float
    eta: float


class FrictionLaw(CoreModel):
    mu_static: float
    mu_coulomb: float
    v_stribeck: float


class Texture(CoreModel):
    spacing: float
    heights: list[list[float]]
    wavelength: float


class BrushParams(CoreModel):
    bristles: Annotated[int, Field(ge=0)]
    rows: Annotated[int, Field(ge=0)]
    longitudinal: ViscoElastic
    lateral: ViscoElastic
    friction_x: FrictionLaw
    friction_y: FrictionLaw
    pressure_exponent: float
    camber_spin_factor: float
    vertical: ViscoElastic | None
    texture: Texture | None


# -- Magic Formula (tirelab_core::mf) -------------------------------------------------------------------

def _mf_params_model() -> type[CoreModel]:
    """The coefficients with the core's names and defaults (missing
    coefficients 0, scaling factors 1, as the core documents)."""
    props = SCHEMAS["MfParams"]["properties"]
    fields = {name: (float, p["default"]) for name, p in props.items()}
    return create_model("MfParams", __base__=CoreModel, __doc__="tirelab_core::mf::MfParams, keyed as in a .tir file.",
                        **fields)


MfParams = _mf_params_model()


# -- coupled model (tirelab_core::coupled) -----------------------------------------------------------------

class GripTable(CoreModel):
    law: Literal["table"] = "table"
    temperature: list[float]
    factor: list[float]


class GripWlf(CoreModel):
    law: Literal["wlf"] = "wlf"
    c1: float
    c2: float
    t_ref: float
    log_speed: list[float]
    factor: list[float]


GripCurve = Annotated[Union[GripTable, GripWlf], Field(discriminator="law")]


class MfMechanics(CoreModel):
    params: MfParams  # type: ignore[valid-type]
    limits: bool
    alpha_star: bool
    transient: bool


class BrushMechanics(CoreModel):
    params: BrushParams
    #: The tire's Magic Formula, whose slip, cornering and camber stiffnesses
    #: the brush takes on its patch at each step (and whose effective rolling
    #: radius gives the wheel spin); None: the bristle stiffnesses as given.
    magic_formula: MfParams | None  # type: ignore[valid-type]


class UseMagicFormula(CoreModel):
    """The `mf` variant of the externally tagged MechanicsConfig."""

    mf: MfMechanics


class UseBrush(CoreModel):
    """The `brush` variant of the externally tagged MechanicsConfig."""

    brush: BrushMechanics


class CoupledConfig(CoreModel):
    mechanics: UseMagicFormula | UseBrush
    grip: GripCurve | None
    #: One of `_core.LAYER_NAMES`.
    grip_layer: str
    coupled: bool
    #: Longest mechanics step, s (the thermal model keeps its dt).
    mechanics_dt: float
    #: Magic Formula steps of at most this share of the relaxation time sigma / |vx|.
    relaxation_fraction: float


@contextmanager
def reported(where: str) -> Iterator[None]:
    """Builds core models inside; a refused value (a non-finite number, say)
    becomes a ParameterError naming `where`, the model and the field."""
    try:
        yield
    except ValidationError as e:
        first = e.errors()[0]
        key = ".".join(str(p) for p in first["loc"])
        raise ParameterError(f"{where}: {e.title}.{key}: {first['msg']}") from None


# -- the wheels of a bike (tirelab_core::vehicle::{wheels, rolling}) -------------------------------------------------

class WheelConfig(CoreModel):
    #: The wheel's body and spin degree of freedom in the MuJoCo model.
    body: int
    spin_dof: int
    unloaded_radius: float
    #: 0 for a knife edge.
    crown_radius: float


class RigidRolling(CoreModel):
    #: N/m, N s/m and N s/m.
    stiffness: float
    damping: float
    creep: float


class WheelsConfig(CoreModel):
    front: WheelConfig
    rear: WheelConfig
    rigid_rolling: RigidRolling


# -- a bike's forces and its rider (tirelab_core::vehicle::{bike, rider}) --------------------------------------------

#: A point or vector in 3-D, as the core's [f64; 3].
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class Path(CoreModel):
    #: Arc length between samples, m; the points, m; the target speed at each, m/s.
    ds: float
    x: list[float]
    y: list[float]
    speed: list[float]


class RiderGains(CoreModel):
    preview: float
    min_preview_distance: float
    roll: float
    roll_rate: float
    steer_rate: float
    speed: float
    speed_integral: float
    speed_preview: float
    max_lean: float
    body_lean: float
    max_body_lean: float
    grip_pace: float


class SpeedFeedforward(CoreModel):
    #: N m s^2/m and N m s^2/m^2.
    torque_per_acceleration: float
    torque_per_speed_squared: float


class DriveConfig(CoreModel):
    #: In the rear frame body's frame, m.
    gearbox_sprocket_centre: Vec3
    gearbox_sprocket_radius: float
    rear_sprocket_radius: float
    max_wheel_torque: float


class BrakesConfig(CoreModel):
    front_share: float
    max_wheel_torque: float


class AeroConfig(CoreModel):
    drag_area: float
    lift_area: float
    air_density: float
    centre_of_pressure: Vec3


class UpperBodyConfig(CoreModel):
    dof: int
    qpos: int
    #: N m/rad and N m s/rad.
    stiffness: float
    damping: float


class BikeConfig(CoreModel):
    front: WheelConfig
    rear: WheelConfig
    rear_frame_body: int
    steer_dof: int
    steer_qpos: int
    fork_qpos: int
    swingarm_qpos: int
    fork_dof: int
    swingarm_dof: int
    fork_damping: float
    swingarm_damping: float
    upper_body: UpperBodyConfig | None
    drive: DriveConfig
    brakes: BrakesConfig
    aero: AeroConfig
    path: Path
    gains: RiderGains
    speed_feedforward: SpeedFeedforward
    t_air: float
    t_track: float
    road_grip: float
    gravity: float
    crash_roll: float
    max_path_error: float
    record_interval: float


# -- the laser experiment (tirelab_core::characterization::experiment) ------------------------------------

class ExperimentLayer(CoreModel):
    name: str
    thickness: float
    heat_capacity: float
    conductivity: float
    conductivity_ratio: Annotated[list[float], Field(min_length=2, max_length=2)]
    cells: int


class Laser(CoreModel):
    power: float
    absorptivity: float
    radius: float
    profile: Literal["gaussian", "top_hat"]
    on: float
    off: float


class FaceExchange(CoreModel):
    convection: float
    emissivity: float
    ambient: float


class Pixel(CoreModel):
    x: float
    y: float


class Camera(CoreModel):
    face: Literal["outer", "inner"]
    pixels: list[Pixel]
    times: list[float]


class ExperimentConfig(CoreModel):
    layers: list[ExperimentLayer]
    in_plane_edges: list[float]
    laser: Laser
    outer: FaceExchange
    inner: FaceExchange
    initial_temperature: float
    dt: float
    duration: float
    cameras: list[Camera]
