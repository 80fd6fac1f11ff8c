"""The `tirelab` command line."""

from __future__ import annotations

import json
import os
import sys
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Optional

try:
    import typer
    import yaml
    from rich.console import Console
    from rich.table import Table

    from . import maneuvers
    from .errors import ParameterError, TirelabError
    from .telemetry import Telemetry
    from .thermal import simulate_thermal
    from .tire import Tire
    from .units import si
except KeyboardInterrupt:  # Ctrl-C while the libraries load: the one line a run's interrupt gives
    sys.stderr.write("tirelab: interrupted\n")
    sys.stderr.flush()
    # at once: a library interrupted half-way through its import can make the interpreter's own exit
    # end by the signal (seen: pandas, under `python -m`), not with the status
    os._exit(130)

app = typer.Typer(help="tirelab: open multi-physical racing tire model.", no_args_is_help=True,
                  pretty_exceptions_enable=False, add_completion=False)
tires_app = typer.Typer(help="Shipped tire parameter sets.", no_args_is_help=True)
telemetry_app = typer.Typer(help="Generate tire telemetry for a maneuver (quasi-steady motorcycle).", no_args_is_help=True)
app.add_typer(tires_app, name="tires")
mechanics_app = typer.Typer(help="Tire mechanics: Magic Formula curves, mechanics with the thermal model.",
                            no_args_is_help=True)
app.add_typer(telemetry_app, name="telemetry")
app.add_typer(mechanics_app, name="mechanics")
fmu_app = typer.Typer(help="The coupled tire as an FMI 3.0 co-simulation FMU.", no_args_is_help=True)
app.add_typer(fmu_app, name="fmu")
study_app = typer.Typer(help="Setup studies: factors over a base ride, run into a store that resumes.",
                        no_args_is_help=True)
app.add_typer(study_app, name="study")
out = Console(width=None if sys.stdout.isatty() else 120)


class Wheel(str, Enum):
    front = "front"
    rear = "rear"
    both = "both"


#: The options of every command that reads a logger file.
LOG_START = typer.Option(None, "--start", help="use the log from this time, e.g. '12 s'")
LOG_END = typer.Option(None, "--end", help="use the log up to this time")
LOG_MAX_GAP = typer.Option("0.5 s", "--max-gap", help="longest gap in a channel filled by interpolation")
LOG_T_AIR = typer.Option("25 degC", "--t-air", help="air temperature, where the log has none")
LOG_T_TRACK = typer.Option("35 degC", "--t-track", help="track temperature, where the log has none")
LOG_ENCODING = typer.Option(None, "--encoding", help="a CSV export's text encoding, if not found by itself")


def _quantity(text: Optional[str], unit: str, what: str, positive: bool = False) -> Optional[float]:
    """An option's quantity in SI units; a bare number is refused (options carry their units)."""
    if text is None:
        return None
    try:
        return si(text, unit, f"option {what}", positive=positive)
    except ParameterError as e:
        raise TirelabError(str(e)) from None


def _checked(text: str, unit: str, what: str, positive: bool = False) -> str:
    """The option's text, once it is known to be a quantity of that unit (the
    maneuvers take quantities and say what is wrong with them in their terms)."""
    _quantity(text, unit, what, positive)
    return text


@contextmanager
def _options(**flags: str):
    """Errors of the run's settings name the option they came from (`ribs =
    0: ...` -> `option --ribs: 0: ...`), not the tire file."""
    try:
        yield
    except ParameterError as e:
        name, _, rest = str(e).partition(" = ")
        if name in flags:
            raise TirelabError(f"option {flags[name]}: {rest}") from None
        raise


def _out_folder(path: Path) -> Path:
    """Checks before a run that its results can be written to `path` (an
    existing folder, or one that can be made), without making it."""
    probe = path
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if path.exists() and not path.is_dir():
        raise TirelabError(f"option --out: {path} is a file, not a folder")
    if not probe.is_dir():
        raise TirelabError(f"option --out: {path} is under {probe}, which is a file")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise TirelabError(f"option --out: {probe} is not writable")
    return path


def _print_summary(summaries: dict[str, dict]) -> None:
    names = dict.fromkeys(s["tire"] for s in summaries.values())
    table = Table(title="tread core against the compound window: " + ", ".join(names))
    for col in ("run", "peak [degC]", "final [degC]", "warm-up [s]", "below [s]", "in [s]", "above [s]",
                "p gauge end [bar]", "energy residual"):
        table.add_column(col, justify="right")
    for name, s in summaries.items():
        w, core = s["window"], s["layers"]["T_tread_core"]
        table.add_row(name, f"{core['peak[degC]']:.1f}", f"{core['final[degC]']:.1f}",
                      "-" if w["warm_up_time[s]"] is None else f"{w['warm_up_time[s]']:.1f}",
                      f"{w['time_below[s]']:.1f}", f"{w['time_in[s]']:.1f}", f"{w['time_above[s]']:.1f}",
                      f"{s['p_inner_air_gauge']['final[bar]']:.3f}", f"{s['energy_balance']['relative_residual']:.1e}")
    out.print(table)


@app.command()
def thermal(
    telemetry: Path = typer.Argument(..., help="telemetry file (.csv or .parquet, units in the column names)"),
    tire: str = typer.Option(..., "--tire", help="shipped tire name or YAML file"),
    out_dir: Path = typer.Option(Path("out"), "--out", help="folder for results and figures"),
    ribs: Optional[int] = typer.Option(None, help="lateral ribs (1-16; default: the tire's)"),
    sectors: int = typer.Option(1, help="1 = circumferentially averaged, >= 3 = rotating tire"),
    dt: Optional[str] = typer.Option(None, help="time step, e.g. '50 ms' (default 0.1 s averaged, 0.01 s rotating)"),
    initial_temperature: Optional[str] = typer.Option(None, help="start temperature, e.g. '80 degC' (default: air)"),
    figures: bool = typer.Option(True, help="write PNG figures"),
    profile: Optional[str] = typer.Option(None, help="TELEMETRY is a logger file (.csv export, .ld): its channel "
                                          "profile (aim, motec, 2d, tirelab or a YAML file)"),
    wheel: Optional[Wheel] = typer.Option(None, help="with --profile: front or rear (default: the tire's position)"),
    bike: Optional[str] = typer.Option(None, help="with --profile: the bike whose mass, geometry and other tire "
                                       "the estimate takes (default: a point-mass Pre-Moto3)"),
    start: Optional[str] = LOG_START, end: Optional[str] = LOG_END, max_gap: str = LOG_MAX_GAP,
    t_air: str = LOG_T_AIR, t_track: str = LOG_T_TRACK, encoding: Optional[str] = LOG_ENCODING,
):
    """Run the layered thermal model of TIRE on TELEMETRY."""
    _out_folder(out_dir)
    t = Tire.load(tire)
    tel = (_telemetry(telemetry) if profile is None else
           _logged(telemetry, profile, wheel, t, bike, start, end, max_gap, t_air, t_track, encoding))
    with _options(ribs="--ribs", sectors="--sectors", dt="--dt"):
        result = simulate_thermal(t, tel, ribs=ribs, sectors=sectors, dt=_quantity(dt, "s", "--dt", positive=True),
                                  initial_temperature=_quantity(initial_temperature, "K", "--initial-temperature"),
                                  progress=sys.stderr.isatty())
    result.write(out_dir, figures=figures)
    _print_summary({t.name: result.summary()})
    out.print(f"results in {out_dir}/")


def _telemetry(path: Path, kinematics: bool = False) -> Telemetry:
    """A telemetry file; one that a logger wrote gets the hint to map it with a profile."""
    from .errors import TelemetryError

    try:
        return Telemetry.read(path, kinematics=kinematics)
    except TelemetryError as e:
        head = path.read_bytes()[:64].lstrip(b"\xef\xbb\xbf\"") if path.is_file() else b""
        if path.suffix.lower() in (".ld", ".xrk", ".xrz") or head.lower().startswith(b"format"):
            raise TelemetryError(f"{e} (a logger file? map its channels with --profile aim, motec, 2d or a "
                                 "profile YAML)") from None
        raise


def _mapped_log(path: Path, profile: str, start: Optional[str], end: Optional[str], max_gap: str,
                encoding: Optional[str]):
    """A logger file's channels mapped by the profile, and the mapping printed:
    what each role was found as, the gaps filled, the sign check."""
    from rich.markup import escape

    from . import loggers

    log = loggers.read(path, encoding=encoding)
    mapped = loggers.map_channels(log, profile, start=_quantity(start, "s", "--start"), end=_quantity(end, "s", "--end"),
                                  max_gap=_quantity(max_gap, "s", "--max-gap", positive=True))
    out.print(f"{escape(log.source)}: {log.format}, {len(log.channels)} channels; profile {mapped.match.profile.name}:")
    for line in mapped.match.describe():
        if "missing" not in line or line.split()[0] in ("speed", "lean", "lateral_acceleration", "yaw_rate"):
            out.print(f"  {escape(line)}")
    for line in mapped.gap_report():
        out.print(f"  gap filled: {escape(line)}")
    out.print(f"  {escape(mapped.signs)}")
    return mapped


def _estimated(mapped, bike, tires: dict | None, t_air: str, t_track: str) -> dict:
    """Both tires' inputs by the quasi-steady estimate, with what it says of them printed."""
    from rich.markup import escape

    from .loggers import estimate
    from .vehicle.maneuvers import crown_and_height

    inputs = estimate.quasi_steady(mapped, bike=bike, tires=tires, t_air=_quantity(t_air, "K", "--t-air", True),
                                   t_track=_quantity(t_track, "K", "--t-track", True))
    gap = estimate.lean_disagreement(mapped, *crown_and_height(bike))
    if gap is not None:
        out.print(f"  the lean's lateral acceleration and the logged one differ by {gap:.2f} m/s^2 rms (a rider "
                  "hanging off leans the bike less than the turn needs; the estimate takes the lean)")
    for end in ("front", "rear"):
        for note in inputs[end].notes:
            out.print(f"  {end}: {escape(note)}")
    return inputs


def _logged(path: Path, profile: str, wheel: Optional[Wheel], tire: Tire, bike: Optional[str], start, end, max_gap,
            t_air, t_track, encoding) -> Telemetry:
    """One tire's inputs estimated from a logger file (quasi-steady), for
    the end of the bike `tire` is made for (or `wheel`, which must agree)."""
    from . import maneuvers as qs

    position = tire.spec.position
    if wheel is Wheel.both or (wheel is not None and wheel.value != position):
        raise TirelabError(f"option --wheel: {tire.name} is a {position} tire: its inputs are the {position} "
                           "wheel's (leave --wheel out, or give a tire of that end)")
    b = None
    if bike is not None:
        from .vehicle import Bike

        b = Bike.load(bike)
    tires = qs.default_tires(dict(b.tires) if b is not None else None)
    tires[position] = tire
    mapped = _mapped_log(path, profile, start, end, max_gap, encoding)
    return _estimated(mapped, b, tires, t_air, t_track)[position]


class Method(str, Enum):
    estimate = "estimate"
    ride = "ride"


@app.command("import")
def import_command(
    log_file: Path = typer.Argument(..., help="logger file: a CSV export (MoTeC i2, AiM Race Studio, 2D) or a MoTeC .ld"),
    profile: str = typer.Option(..., help="channel profile: aim, motec, 2d, tirelab, or a profile YAML"),
    bike: Optional[str] = typer.Option(None, help="shipped bike name or bike YAML (needed by --method ride; the "
                                       "estimate takes its mass, geometry and tires)"),
    method: Method = typer.Option(Method.estimate, help="estimate: quasi-steady point-mass bike; ride: the multibody "
                                  "bike and rider replay the logged speed and lean"),
    gps: bool = typer.Option(False, "--gps", help="with --method ride: follow the GPS path at the logged speed "
                             "instead of the line the lean holds"),
    out_dir: Path = typer.Option(Path("import-out"), "--out", help="folder for the tire inputs and results"),
    start: Optional[str] = LOG_START, end: Optional[str] = LOG_END, max_gap: str = LOG_MAX_GAP,
    t_air: str = LOG_T_AIR, t_track: str = LOG_T_TRACK, encoding: Optional[str] = LOG_ENCODING,
    figures: bool = typer.Option(True, help="write PNG figures"),
):
    """Read LOG_FILE, map its channels with PROFILE, derive both tires' inputs and run both tires
    coupled (Magic Formula, grip and pressure from the thermal state); write front_inputs.csv,
    rear_inputs.csv and each tire's results (estimate), or the ride (ride)."""
    from .loggers import estimate

    _out_folder(out_dir)
    b = None
    if bike is not None:
        from .vehicle import Bike

        b = Bike.load(bike)
    if method is Method.ride and b is None:
        raise TirelabError("option --bike: --method ride needs the bike that replays the log")
    mapped = _mapped_log(log_file, profile, start, end, max_gap, encoding)
    if method is Method.ride:
        from .vehicle import maneuvers as mv

        m = estimate.gps_maneuver(mapped) if gps else mv.replay(estimate.trace(mapped, b), bike=b)
        # the ride takes one air and one track temperature: the logged ones' means, else the options'
        air, track = estimate.temperatures(mapped, _quantity(t_air, "K", "--t-air", True),
                                           _quantity(t_track, "K", "--t-track", True))
        result = _ride_with_progress(b, m, t_air=float(sum(air) / len(air)), t_track=float(sum(track) / len(track)))
        result.write(out_dir)
        _print_ride({f"{b.name} replay of {log_file.name}": result.summary()})
        out.print(f"results in {out_dir}/")
        return
    from . import maneuvers as qs
    from .coupled import simulate_tire

    tires = qs.default_tires(dict(b.tires) if b is not None else None)
    inputs = _estimated(mapped, b, tires, t_air, t_track)
    results = {end: simulate_tire(tires[end], inputs[end], mechanics="mf", coupled=True) for end in ("front", "rear")}
    for end in ("front", "rear"):
        inputs[end].write(out_dir / f"{end}_inputs.csv")
        results[end].write(out_dir / end, figures=figures)
    _print_summary({f"{end} ({tires[end].name})": results[end].summary() for end in ("front", "rear")})
    out.print(f"tire inputs and results in {out_dir}/ (front_inputs.csv, rear_inputs.csv, front/, rear/)")


@fmu_app.command("export")
def fmu_export(
    out_file: Path = typer.Argument(..., help="the FMU to write (.fmu)"),
    tire: str = typer.Option(..., "--tire", help="shipped tire name or YAML file"),
    brush: bool = typer.Option(False, "--brush", help="brush model instead of the Magic Formula"),
    coupled: bool = typer.Option(True, help="grip and pressure follow the thermal state"),
    ribs: Optional[int] = typer.Option(None, help="lateral ribs (1-16; default: the tire's)"),
    dt: Optional[str] = typer.Option(None, help="thermal step, e.g. '0.1 s'"),
    initial_temperature: str = typer.Option("20 degC", help="start temperature (an FMU parameter too)"),
):
    """Write OUT_FILE, an FMI 3.0 co-simulation FMU of TIRE (native library, no Python inside): inputs the
    wheel state (Fz vx slip_ratio slip_angle camber T_air T_track), outputs forces, moments, spin,
    powers, grip, pressure, patch and layer temperatures; parameters initial temperatures, inflation
    pressure, mechanics step, road grip."""
    from . import fmu

    with _options(ribs="--ribs", dt="--dt"):
        path = fmu.export(Tire.load(tire), out_file, mechanics="brush" if brush else "mf", coupled=coupled, ribs=ribs,
                          dt=_quantity(dt, "s", "--dt", positive=True),
                          initial_temperature=_quantity(initial_temperature, "K", "--initial-temperature", True))
    out.print(f"{path}: FMI 3.0 co-simulation, model identifier {fmu.MODEL_IDENTIFIER}, {fmu.PLATFORM}")


@app.command("characterize")
def characterize(
    experiment_file: Path = typer.Argument(..., help="EXPERIMENT.yaml: the laser, faces, cameras and their files"),
    tire: str = typer.Option(..., "--tire", help="the base tire (shipped name or YAML file)"),
    out_file: Path = typer.Option(..., "--out", help="the fitted tire to write (.yaml)"),
    figure: Optional[Path] = typer.Option(None, help="measured against fitted curves (default: beside --out, .png)"),
    starts: Optional[int] = typer.Option(None, min=1, max=64, help="local fits from spread starts (default: the "
                                         "experiment's fit.starts)"),
):
    """Identify the layers' conductivity and heat capacity from a laser heating test: fit the experiment's 3D
    model to the cameras' records, print the values with their confidence intervals, correlations and what
    the test cannot identify (and which change of it would), and write the fitted tire (the base tire with
    the identified properties and the fit's covariance) and a figure."""
    from .characterization import Experiment, fit
    from .characterization.output import figure as draw, write_fitted_tire

    if out_file.suffix.lower() not in (".yaml", ".yml"):
        raise ParameterError(f"--out {out_file}: the fitted tire is a YAML file (.yaml)")
    if not out_file.parent.is_dir():
        raise ParameterError(f"--out {out_file}: no folder {out_file.parent}")
    picture = figure or out_file.with_suffix(".png")
    if picture.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise ParameterError(f"--figure {picture}: a .png, .svg or .pdf file")
    if not picture.parent.is_dir():
        raise ParameterError(f"--figure {picture}: no folder {picture.parent}")
    result = fit(Experiment.load(experiment_file), Tire.load(tire), starts=starts)
    out.print(result.report(), markup=False, highlight=False)
    if not result.parameters:
        raise ParameterError(f"{experiment_file}: the test identified none of the parameters: no fitted tire written")
    draw(result, picture)
    write_fitted_tire(result, out_file)
    out.print(f"fitted tire {out_file}; figure {picture}")


@tires_app.command("list")
def tires_list():
    """List the shipped tires."""
    for name in Tire.names():
        t = Tire.load(name)
        out.print(f"{name:<24} {t.spec.description}")


@tires_app.command("show")
def tires_show(name: str = typer.Argument(..., help="shipped tire name or YAML file")):
    """Show a tire's parameters (as written, with sources) and derived sizes."""
    out.print(yaml.safe_dump(Tire.load(name).describe(), sort_keys=False, width=100), markup=False, highlight=False)


@telemetry_app.callback()
def telemetry_group():
    """Tire telemetry of a maneuver; weather and sampling are options of each, e.g.
    `tirelab telemetry slalom --t-track "45 degC" --out slalom.csv`."""


def _conditions(t_air: str, t_track: str, rate: str) -> maneuvers.Conditions:
    return maneuvers.Conditions(t_air=_checked(t_air, "K", "--t-air"), t_track=_checked(t_track, "K", "--t-track"),
                                rate=_checked(rate, "Hz", "--rate", positive=True))


T_AIR = typer.Option("25 degC", "--t-air", help="ambient air temperature")
T_TRACK = typer.Option("35 degC", "--t-track", help="track surface temperature")
RATE = typer.Option("100 Hz", "--rate", help="sample rate")


def _write_generated(runs: dict[str, Telemetry], path: Path, wheel: Wheel) -> None:
    wheels = ["front", "rear"] if wheel is Wheel.both else [wheel.value]
    for w in wheels:
        target = path if len(wheels) == 1 else path.with_name(f"{path.stem}_{w}{path.suffix}")
        runs[w].write(target)
        out.print(f"{w} tire telemetry: {target} ({len(runs[w])} rows, {runs[w].duration:.1f} s)")


@telemetry_app.command("slalom")
def telemetry_slalom(
    out_file: Path = typer.Option(..., "--out", help="output .csv or .parquet"),
    speed: str = typer.Option("60 km/h", help="constant speed"),
    cone_spacing: str = typer.Option("20 m", help="distance between cones"),
    line: str = typer.Option("tight", help="tight (1 m from the cones), wide (2 m), or a distance like '1.5 m'"),
    duration: str = typer.Option("60 s"),
    wheel: Wheel = typer.Option(Wheel.rear, help="which tire's channels to write (both: two files)"),
    t_air: str = T_AIR, t_track: str = T_TRACK, rate: str = RATE,
):
    """Slalom through cones at constant speed."""
    line_value = line if line in maneuvers.LINES else _checked(line, "m", "--line")
    runs = maneuvers.slalom(speed=_checked(speed, "m/s", "--speed"), cone_spacing=_checked(cone_spacing, "m", "--cone-spacing"),
                            line=line_value, duration=_checked(duration, "s", "--duration"),
                            conditions=_conditions(t_air, t_track, rate))
    _write_generated(runs, out_file, wheel)


@telemetry_app.command("corner")
def telemetry_corner(
    out_file: Path = typer.Option(..., "--out", help="output .csv or .parquet"),
    speed: str = typer.Option("60 km/h"),
    radius: str = typer.Option("30 m"),
    duration: str = typer.Option("30 s"),
    direction: str = typer.Option("left", help="left or right"),
    wheel: Wheel = typer.Option(Wheel.rear),
    t_air: str = T_AIR, t_track: str = T_TRACK, rate: str = RATE,
):
    """Steady cornering on a circle."""
    runs = maneuvers.corner(speed=_checked(speed, "m/s", "--speed"), radius=_checked(radius, "m", "--radius"),
                            duration=_checked(duration, "s", "--duration"), direction=direction,
                            conditions=_conditions(t_air, t_track, rate))
    _write_generated(runs, out_file, wheel)


@telemetry_app.command("straight")
def telemetry_straight(
    out_file: Path = typer.Option(..., "--out", help="output .csv or .parquet"),
    top_speed: str = typer.Option("100 km/h"),
    acceleration: str = typer.Option("4 m/s^2"),
    braking: str = typer.Option("8 m/s^2"),
    hold: str = typer.Option("2 s", help="time at top speed"),
    wheel: Wheel = typer.Option(Wheel.rear),
    t_air: str = T_AIR, t_track: str = T_TRACK, rate: str = RATE,
):
    """Straight-line acceleration from rest, then braking to rest."""
    runs = maneuvers.straight(top_speed=_checked(top_speed, "m/s", "--top-speed"),
                              acceleration=_checked(acceleration, "m/s^2", "--acceleration"),
                              braking=_checked(braking, "m/s^2", "--braking"), hold=_checked(hold, "s", "--hold"),
                              conditions=_conditions(t_air, t_track, rate))
    _write_generated(runs, out_file, wheel)


def _magic_formula(tire: str):
    """A `.tir` file or shipped set by name (at its INFLPRES), or the Magic
    Formula named by a tire YAML (at the tire's inflation pressure): the
    model and the gauge pressure to evaluate it at (None: INFLPRES)."""
    from .magic_formula import MagicFormula

    if tire.endswith((".yaml", ".yml")) or tire in Tire.names():
        t = Tire.load(tire)
        return MagicFormula.of_tire(t), t.spec.inflation.pressure
    return MagicFormula.load(tire), None


@mechanics_app.command("curves")
def mechanics_curves(
    tire: str = typer.Option(..., "--tire", help="shipped tire or .tir name, a tire YAML or a .tir file"),
    out_dir: Path = typer.Option(Path("curves"), "--out", help="folder for curves.csv and curves.png"),
    loads: Optional[str] = typer.Option(None, help="loads, comma separated, e.g. '500 N,1100 N' (default 0.5/1/1.5 FNOMIN)"),
    cambers: str = typer.Option("0 deg", help="cambers, comma separated, e.g. '0 deg,30 deg,50 deg'"),
    speed: Optional[str] = typer.Option(None, help="forward speed (default LONGVL of the file)"),
):
    """Fy-alpha, Mz-alpha and Fx-kappa at several loads and cambers: CSV and PNG."""
    from . import plots

    mf, pressure = _magic_formula(tire)
    fz = None if loads is None else [_quantity(x, "N", "--loads") for x in loads.split(",")]
    g = [_quantity(x, "rad", "--cambers") for x in cambers.split(",")]
    curves = mf.curves(loads=fz, cambers=g, vx=_quantity(speed, "m/s", "--speed"), pressure=pressure)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = curves.assign(slip=curves.slip.where(curves.sweep == "kappa", curves.slip * 180 / 3.141592653589793),
                          gamma=curves.gamma * 180 / 3.141592653589793)
    table = table.rename(columns={"Fz": "Fz[N]", "gamma": "camber[deg]", "slip": "slip[deg or -]", "Fx": "Fx[N]",
                                  "Fy": "Fy[N]", "Mz": "Mz[N*m]"})
    table.to_csv(out_dir / "curves.csv", index=False, float_format="%.6g")
    plots.mechanics_curves(curves, f"{Path(mf.tir.source).name}: MF {mf.version / 10:.1f}", path=out_dir / "curves.png")
    out.print(f"curves of {Path(mf.tir.source).name} in {out_dir}/ (curves.csv, curves.png)")


@mechanics_app.command("run")
def mechanics_run(
    kinematics: Path = typer.Argument(..., help="kinematics file (Fz vx slip_ratio slip_angle camber T_air T_track)"),
    tire: str = typer.Option(..., "--tire", help="shipped tire name or YAML file"),
    brush: bool = typer.Option(False, "--brush", help="brush model instead of the Magic Formula"),
    coupled: bool = typer.Option(False, "--coupled", help="grip and pressure follow the thermal state"),
    out_dir: Path = typer.Option(Path("out"), "--out", help="folder for results and figures"),
    ribs: Optional[int] = typer.Option(None, help="lateral ribs (1-16; default: the tire's)"),
    initial_temperature: Optional[str] = typer.Option(None, help="start temperature, e.g. '80 degC' (default: air)"),
    figures: bool = typer.Option(True, help="write PNG figures"),
    profile: Optional[str] = typer.Option(None, help="KINEMATICS is a logger file (.csv export, .ld): its channel "
                                          "profile (aim, motec, 2d, tirelab or a YAML file)"),
    wheel: Optional[Wheel] = typer.Option(None, help="with --profile: front or rear (default: the tire's position)"),
    bike: Optional[str] = typer.Option(None, help="with --profile: the bike whose mass, geometry and other tire "
                                       "the estimate takes (default: a point-mass Pre-Moto3)"),
    start: Optional[str] = LOG_START, end: Optional[str] = LOG_END, max_gap: str = LOG_MAX_GAP,
    t_air: str = LOG_T_AIR, t_track: str = LOG_T_TRACK, encoding: Optional[str] = LOG_ENCODING,
):
    """Forces and temperatures of TIRE from KINEMATICS (mechanics + thermal model)."""
    from .coupled import simulate_tire

    _out_folder(out_dir)
    t = Tire.load(tire)
    kin = (_telemetry(kinematics, kinematics=True) if profile is None else
           _logged(kinematics, profile, wheel, t, bike, start, end, max_gap, t_air, t_track, encoding))
    with _options(ribs="--ribs"):
        result = simulate_tire(t, kin, mechanics="brush" if brush else "mf",
                               coupled=coupled, ribs=ribs,
                               initial_temperature=_quantity(initial_temperature, "K", "--initial-temperature"),
                               progress=sys.stderr.isatty())
    result.write(out_dir, figures=figures)
    _print_summary({t.name: result.summary()})
    m = result.summary()["mechanics"]
    out.print(f"{m['model']} ({'coupled' if coupled else 'uncoupled'}): peak |Fy| {m['peak_abs_Fy[N]']:.0f} N, "
              f"peak |Fx| {m['peak_abs_Fx[N]']:.0f} N, mean sliding power {m['mean_sliding_power[W]']:.0f} W")
    out.print(f"results in {out_dir}/")


class RideManeuver(str, Enum):
    slalom = "slalom"
    steady_turn = "steady-turn"
    straight = "straight"
    lane_change = "lane-change"
    lap = "lap"
    replay = "replay"


class Line(str, Enum):
    tight = "tight"
    wide = "wide"


def _ride_maneuver(kind: RideManeuver, line: Line, speed: Optional[str], cones: int, spacing: str, radius: str,
                   duration: str, length: str, final_speed: Optional[str], track: str, laps: int, trace: Optional[Path]):
    from .vehicle import maneuvers as mv

    # --speed when given; else each maneuver's own default (a lap's top speed is 40 m/s, a slalom's 14).
    fast = {} if speed is None else {"speed": _checked(speed, "m/s", "--speed", True)}
    if kind is RideManeuver.lap:
        return mv.lap(track, laps=laps, **({"top_speed": fast["speed"]} if fast else {}))
    if kind is RideManeuver.replay:
        if trace is None:
            raise TirelabError("option --trace: a replay needs a trace CSV (t, speed, lean with units)")
        return mv.replay(trace)
    if kind is RideManeuver.slalom:
        return mv.slalom(line=line.value, cones=cones, cone_spacing=_checked(spacing, "m", "--spacing", True), **fast)
    if kind is RideManeuver.steady_turn:
        return mv.steady_turn(radius=_checked(radius, "m", "--radius", True),
                              duration=_checked(duration, "s", "--duration", True), **fast)
    if kind is RideManeuver.straight:
        return mv.straight(length=_checked(length, "m", "--length", True),
                           final_speed=None if final_speed is None else _checked(final_speed, "m/s", "--final-speed", True),
                           **fast)
    return mv.lane_change(**fast)


def _ride_with_progress(bike, maneuver, **kw):
    from rich.progress import Progress

    from .vehicle import ride

    if not sys.stderr.isatty():
        return ride(bike, maneuver, **kw)
    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(f"riding {maneuver.name}", total=1.0)
        result = ride(bike, maneuver, progress=lambda t, total: bar.update(task, completed=min(t / total, 1.0)), **kw)
    return result


def _print_ride(summaries: dict[str, dict]) -> None:
    table = Table(title="rides: rear and front tires")
    for col in ("ride", "t [s]", "mean speed [m/s]", "peak roll [deg]", "rear |Fx| [N]", "rear |Fy| [N]",
                "rear core [degC]", "front core [degC]", "rear IR centre [degC]", "in window rear / front [s]",
                "real time x", "crashed"):
        table.add_column(col, justify="right")
    for name, s in summaries.items():
        table.add_row(name, f"{s['duration[s]']:.1f}", f"{s['mean_speed[m/s]']:.2f}", f"{s['peak_abs_roll[deg]']:.1f}",
                      f"{s['rear']['mean_abs_Fx[N]']:.0f}", f"{s['rear']['mean_abs_Fy[N]']:.0f}",
                      f"{s['rear']['final_T_tread_core[degC]']:.2f}", f"{s['front']['final_T_tread_core[degC]']:.2f}",
                      f"{s['rear']['final_T_ir_centre[degC]']:.2f}",
                      f"{s['rear']['time_in_window[s]']:.0f} / {s['front']['time_in_window[s]']:.0f}",
                      f"{s['realtime_factor[-]']:.0f}", s["crashed"] or "-")
    out.print(table)


@app.command("ride")
def ride_command(
    bike: str = typer.Argument(..., help="shipped bike name or bike YAML file"),
    maneuver: RideManeuver = typer.Option(RideManeuver.slalom, help="what the rider rides"),
    line: Line = typer.Option(Line.tight, help="slalom line: tight (path A) or wide (path B)"),
    speed: Optional[str] = typer.Option(None, help="target speed (a lap's top speed); default: the maneuver's own"),
    cones: int = typer.Option(10, help="slalom cones"),
    spacing: str = typer.Option("18 m", help="slalom cone spacing"),
    radius: str = typer.Option("40 m", help="steady turn radius"),
    duration: str = typer.Option("20 s", help="steady turn duration"),
    length: str = typer.Option("200 m", help="straight length"),
    final_speed: Optional[str] = typer.Option(None, help="straight: speed to reach"),
    track: str = typer.Option(
        "test_circuit", help="lap: shipped track name or centerline CSV (x[m], y[m]; with width[m], ridden on the racing line)"),
    laps: int = typer.Option(1, help="lap: how many"),
    trace: Optional[Path] = typer.Option(None, help="replay: CSV of t, speed, lean (units in the header)"),
    road_grip: float = typer.Option(1.0, help="road grip factor on the tires' friction"),
    t_air: str = typer.Option("25 degC", help="air temperature"),
    t_track: str = typer.Option("35 degC", help="track temperature"),
    dt: str = typer.Option("1 ms", help="multibody step"),
    out_dir: Path = typer.Option(Path("ride-out"), "--out", help="folder for the results"),
):
    """Ride BIKE through a maneuver (multibody bike, virtual rider, both tires coupled) and write
    vehicle.csv, front.csv, rear.csv, summary.json and ride.png."""
    from .vehicle import Bike

    _out_folder(out_dir)
    m = _ride_maneuver(maneuver, line, speed, cones, spacing, radius, duration, length, final_speed, track, laps, trace)
    with _options(dt="--dt", t_air="--t-air", t_track="--t-track", road_grip="--road-grip"):
        result = _ride_with_progress(Bike.load(bike), m, dt=_checked(dt, "s", "--dt", True), road_grip=road_grip,
                                     t_air=_checked(t_air, "K", "--t-air", True),
                                     t_track=_checked(t_track, "K", "--t-track", True))
    result.write(out_dir)
    _print_ride({f"{bike} {m.name}": result.summary()})
    out.print(f"results in {out_dir}/")


@app.command()
def demo(out_dir: Path = typer.Option(Path("demo-out"), "--out", help="folder for the demo results"),
         cones: int = typer.Option(30, help="slalom cones (18 m apart)"),
         laps: int = typer.Option(8, help="laps of the race stint"),
         study: str = typer.Option("warmers_and_pressure_race_lap", help="the setup study to run and report (a shipped "
                                   "study's name or a STUDY.yaml)")):
    """Ride the source paper's Pre-Moto3 through its slalom on both lines (tight, path A; wide, path B),
    and on Moto3-size slicks a race stint from warmers (laps of the test circuit at a racer's pace),
    both tires coupled with 16 ribs; write each ride (vehicle, both tires, figure) and print the summary;
    then run a small setup study (warmers and rear pressure on a race lap) and write its report."""
    from .report import write_report
    from .study import Study

    from .vehicle import Bike
    from .vehicle import maneuvers as mv

    from . import warmers

    _out_folder(out_dir)
    bike = Bike.load("pre_moto3")
    summaries = {}
    for line in ("tight", "wide"):
        result = _ride_with_progress(bike, mv.slalom(line=line, cones=cones))
        result.write(out_dir / f"slalom_{line}")
        summaries[f"pre_moto3 slalom {line}"] = result.summary()
    # A race stint: the same bike on Moto3-size slicks, from warmers, 8 laps at
    # a racer's pace (ridden at the square root of the tires' grip factor).
    racer = Bike.load("pre_moto3_moto3_tires")
    warm = {end: warmers.warm(racer.tires[end], temperature="80 degC", duration="60 min", wait="2 min")
            for end in ("front", "rear")}
    result = _ride_with_progress(racer, mv.lap(laps=laps, **mv.RACE_PACE), initial_temperature=warm,
                                 gains=mv.RACER_GAINS)
    result.write(out_dir / "race_stint")
    summaries[f"pre_moto3_moto3_tires {laps} lap{'s' if laps > 1 else ''} from warmers"] = result.summary()
    (out_dir / "summary.json").write_text(json.dumps(summaries, indent=2))
    _print_ride(summaries)
    the_study = Study.load(study)
    table = the_study.run(out_dir / "study")
    page = write_report(out_dir / "study")
    out.print(f"study {the_study.name}: {len(table)} runs, {int(table['crashed'].sum())} crashed; report {page}")
    out.print(f"demo results and figures in {out_dir}/ (slalom_tight/, slalom_wide/, race_stint/: vehicle.csv, "
              "front.csv, rear.csv, ride.png; summary.json; study/: table.csv, report.html, figures/)")


@study_app.command("run")
def study_run(study_file: Path = typer.Argument(..., help="STUDY.yaml"),
              out_dir: Optional[Path] = typer.Option(None, "--out", help="the study's store (default NAME-results/ beside the file)"),
              workers: Optional[int] = typer.Option(None, help="processes (default: all cores)"),
              dask: Optional[str] = typer.Option(None, "--dask", help="ride on Dask: 'local' (a LocalCluster of WORKERS "
                                                  "processes) or a scheduler's address, tcp://HOST:PORT"),
              report: bool = typer.Option(False, "--report", help="also write the study's report (report.html)")):
    """Ride every case of a study not yet in its store; write its table (table.csv) and say what was ridden."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from .study import Study

    study = Study.load(study_file)
    folder = Path(out_dir or study.default_folder)
    total = len(study.cases) or study.design.options.get("trials", 0)
    with Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                  TimeRemainingColumn(), console=Console(stderr=True), transient=True,
                  disable=not sys.stderr.isatty()) as bar:
        task = bar.add_task(f"study {study.name}", total=total)
        table = study.run(folder, workers=workers, dask=dask,
                          progress=lambda done, total: bar.update(task, completed=done, total=total))
    ridden = table.attrs["ridden"]
    failed = int((table["error"] != "").sum()) if "error" in table else 0
    crashed = int(table["crashed"].fillna(False).astype(bool).sum()) if "crashed" in table else 0
    out.print(f"study {study.name}: {len(table)} {'trials' if study.design.kind == 'optimize' else 'cases'}, "
              f"{ridden} ridden now, {len(table) - ridden - failed} already stored; {crashed} crashed, {failed} failed; "
              f"table {folder / 'table.csv'}")
    if failed:
        for _, row in table[table["error"] != ""].iterrows():
            print(f"tirelab: case {row['key']}: {row['error']}", file=sys.stderr)
    if report:
        _report(folder)


def _report(folder: Path, runs: Optional[str] = None) -> None:
    from .report import write_report

    page = write_report(folder, runs=runs.split(",") if runs else None)
    out.print(f"report {page} (and its figures in {page.parent / 'figures'}/)")


@study_app.command("report")
def study_report(study_dir: Path = typer.Argument(..., help="a study's results folder (or its STUDY.yaml)"),
                 runs: Optional[str] = typer.Option(None, help="the runs whose temperatures to plot: keys, comma-separated "
                                                    "(default: up to 6 across the table)")):
    """Write a study's report: report.html (self-contained) and PNG figures."""
    _report(_study_folder(study_dir), runs)


@app.command("report")
def report_command(study_dir: Path = typer.Argument(..., help="a study's results folder (or its STUDY.yaml)"),
                   runs: Optional[str] = typer.Option(None, help="keys of the runs whose temperatures to plot")):
    """Write a study's report (the same as `tirelab study report`)."""
    _report(_study_folder(study_dir), runs)


def _study_folder(path: Path) -> Path:
    """A results folder, or the default one of a study file."""
    if path.is_file() and path.suffix.lower() in (".yaml", ".yml"):
        from .study import Study

        return Study.load(path).default_folder
    return path


@study_app.command("status")
def study_status(study_file: Path = typer.Argument(..., help="STUDY.yaml"),
                 out_dir: Optional[Path] = typer.Option(None, "--out", help="the study's store")):
    """How many of a study's cases are stored."""
    from .study import Study
    from .study.store import Store

    study = Study.load(study_file)
    folder = Path(out_dir or study.default_folder)
    done = Store(folder).done() if Store.exists(folder) else set()
    if study.design.kind == "optimize":  # its cases are asked as it runs: the runs stored of its trials
        out.print(f"study {study.name}: an optimization of {study.design.options['trials']} trials; "
                  f"{len(done)} runs stored in {folder}/")
        return
    n = len(done & {c.key for c in study.cases})
    out.print(f"study {study.name}: {n} of {len({c.key for c in study.cases})} cases stored in {folder}/")


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import version

        out.print(f"tirelab {version('tirelab')}")
        raise typer.Exit()


@app.callback()
def tirelab_options(version: bool = typer.Option(False, "--version", is_eager=True, callback=_version,
                                                 help="print the version and exit")):
    """tirelab: open multi-physical racing tire model."""


def _fail(message: str, code: int) -> None:
    print(f"tirelab: {message}", file=sys.stderr)
    sys.exit(code)


def main() -> None:
    """The command line: every failure is one line on stderr; exit status 2
    for bad input or usage, 130 when interrupted."""
    try:
        code = app(standalone_mode=False, prog_name="tirelab")
    except TirelabError as e:
        _fail(f"error: {e}", 2)
    except KeyboardInterrupt:
        code = 130
    except Exception as e:
        if not (hasattr(e, "format_message") and hasattr(e, "exit_code")):  # not a usage error: a bug
            raise
        if type(e).__name__ == "NoArgsIsHelpError":
            print(e.format_message())
            sys.exit(0)
        ctx = getattr(e, "ctx", None)
        hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
        _fail(f"error: {e.format_message()}{hint}", e.exit_code)
    except BaseException as e:
        if type(e).__name__ != "PanicException":
            raise
        _fail(f"internal error in the core, please report it: {e}", 70)
    if code == 130:
        # the run has unwound (its writes cleaned, its workers stopped); leave at once: an import or a
        # library call cut short by the signal can make the interpreter's own exit crash
        print("tirelab: interrupted", file=sys.stderr)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(130)
    sys.exit(code or 0)


if __name__ == "__main__":
    main()
