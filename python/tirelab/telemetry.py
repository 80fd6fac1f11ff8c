"""Telemetry in: the tire input channels of Table 2 of the thermoRIDE paper,
from CSV or Parquet with units in the column names, converted to SI and
validated (errors name the file, the channel and the row)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from .contract import INPUT_CHANNELS
from .errors import TelemetryError, csv_problem, one_line
from .files import written_whole
from .units import split_label, to_si, unit_hint

#: Per channel: (SI unit, lowest and highest physically possible value, SI).
LIMITS: dict[str, tuple[str, float, float]] = {
    "t": ("s", -np.inf, np.inf),
    "Fz": ("N", -50e3, 50e3),
    "Fx": ("N", -50e3, 50e3),
    "Fy": ("N", -50e3, 50e3),
    "vx": ("m/s", -150.0, 150.0),
    "slip_ratio": ("1", -5.0, 5.0),
    "slip_angle": ("rad", -np.radians(60), np.radians(60)),
    "omega": ("rad/s", -1500.0, 1500.0),
    "camber": ("rad", -np.radians(70), np.radians(70)),
    "T_air": ("K", 233.15, 333.15),
    "T_track": ("K", 233.15, 363.15),
}
#: The input channels, named and ordered by the core (`INPUT_CHANNELS`), after the time.
INPUTS: tuple[str, ...] = INPUT_CHANNELS
CHANNELS: dict[str, tuple[str, float, float]] = {c: LIMITS[c] for c in ("t", *INPUTS)}
#: Channels a kinematics file may leave out: the tire computes them (the forces
#: by its mechanics, omega from the slip ratio with the effective rolling
#: radius), and does not read them when given. Any other column, such as a
#: lateral velocity `vy` (the slip angle carries it), is ignored.
KINEMATICS_OPTIONAL = ("Fx", "Fy", "omega")
#: Units written to files: SI, except the temperatures race engineers read in degC.
WRITE_UNITS = {c: ("degC" if c.startswith("T_") else u) for c, (u, _, _) in CHANNELS.items()}
WRITE_UNITS.update(slip_ratio="-", slip_angle="deg", camber="deg")
#: A value within this fraction of a physical bound is at the bound (-40 degC
#: converts to 233.15000000000003 K or 233.14999999999998 K).
BOUND_TOLERANCE = 1e-9
#: The lateral sign check (docs/conventions.md): the normalized linear tire of
#: the ISO signs, Fy ~ -(K_ALPHA alpha + K_GAMMA gamma) Fz, rows that count
#: (Fz and |Fy|/Fz above these), how many of them at least, and the share of
#: them that must disagree before a channel is called flipped.
K_ALPHA, K_GAMMA = 13.0, 0.85
SIGN_CHECK_MIN_FZ = 100.0
SIGN_CHECK_MIN_FY_RATIO = 0.05
SIGN_CHECK_MIN_ROWS = 10
SIGN_CHECK_SHARE = 0.9


class Telemetry:
    """Tire input channels in SI units, one row per sample, time in `t`.

    Build with `Telemetry.read(path)` or `Telemetry.from_dataframe(df)`;
    `.data` is the SI frame (columns `t Fz Fx Fy vx slip_ratio slip_angle
    omega camber T_air T_track`).
    """

    def __init__(self, data: pd.DataFrame, source: str = "<dataframe>", filled: tuple[str, ...] = ()):
        self.data = data
        self.source = source
        #: Optional channels that were absent and hold zeros.
        self.filled = filled
        #: What the maker of these inputs says of them (an estimate's rows beyond the tire's grip).
        self.notes: tuple[str, ...] = ()

    # -- reading -----------------------------------------------------------
    @classmethod
    def read(cls, path: str | Path, kinematics: bool = False) -> "Telemetry":
        path = Path(path)
        if not path.exists():
            raise TelemetryError(f"{path}: no such file")
        suffix = path.suffix.lower()
        try:
            if suffix == ".csv":
                df = pd.read_csv(path)
                return cls.from_dataframe(df, source=str(path), first_line=2, kinematics=kinematics)
            if suffix in (".parquet", ".pq"):
                import pyarrow.parquet as pq

                table = pq.read_table(path)
                meta = table.schema.metadata or {}
                units = None
                if b"tirelab.units" in meta:
                    units = json.loads(meta[b"tirelab.units"])
                else:
                    units = {f.name: f.metadata[b"unit"].decode() for f in table.schema if f.metadata and b"unit" in f.metadata}
                return cls.from_dataframe(table.to_pandas(), units=units or None, source=str(path), kinematics=kinematics)
        except TelemetryError:
            raise
        except pd.errors.ParserError as e:
            raise TelemetryError(f"{path}: {csv_problem(e)}") from None
        except Exception as e:  # a file the readers cannot parse at all
            raise TelemetryError(f"{path}: cannot read: {one_line(e)}") from None
        raise TelemetryError(f"{path}: unknown telemetry format '{suffix}' (use .csv or .parquet)")

    @classmethod
    def from_dataframe(cls, df: pd.DataFrame, units: dict[str, str] | None = None, source: str = "<dataframe>",
                       first_line: int | None = None, kinematics: bool = False) -> "Telemetry":
        """Columns named `name[unit]`, or plain names with `units` {name: unit}.
        Extra columns (a lateral velocity `vy`, say) are ignored. `first_line` is the file line of row 0,
        for messages. `kinematics=True` accepts files without the channels
        the mechanics compute (KINEMATICS_OPTIONAL)."""

        def where(row: int) -> str:
            return f"row {row}" + (f" (line {row + first_line})" if first_line is not None else "")

        found: dict[str, tuple[str, str]] = {}
        for col in df.columns:
            name, unit = split_label(col)
            if units and name in units and unit is None:
                unit = units[name]
            if name in CHANNELS:
                if name in found:
                    raise TelemetryError(f"{source}: channel '{name}' appears twice")
                found[name] = (col, unit)
        optional = KINEMATICS_OPTIONAL if kinematics else ()
        missing = [c for c in CHANNELS if c not in found and c not in optional]
        if missing:
            raise TelemetryError(f"{source}: missing channel(s) {', '.join(missing)} (need {' '.join(CHANNELS)})")
        if len(df) < 2:
            raise TelemetryError(f"{source}: needs at least two rows, has {len(df)}")
        si = {}
        for name, (col, unit) in found.items():
            si_unit, lo, hi = CHANNELS[name]
            if unit is None:
                raise TelemetryError(f"{source}: channel '{name}' has no unit; write it as '{name}[{WRITE_UNITS[name]}]'")
            raw = pd.to_numeric(df[col], errors="coerce").to_numpy(dtype=float)
            bad = np.flatnonzero(~np.isfinite(raw))
            if bad.size:
                raise TelemetryError(f"{source}: channel '{name}', {where(int(bad[0]))}: not a number ({df[col].iloc[bad[0]]!r})")
            try:
                values = to_si(raw, unit, si_unit)
            except ValueError as e:
                raise TelemetryError(f"{source}: channel '{name}': {e}{unit_hint(unit, si_unit)}") from None
            slack_lo = BOUND_TOLERANCE * abs(lo) if np.isfinite(lo) else 0.0
            slack_hi = BOUND_TOLERANCE * abs(hi) if np.isfinite(hi) else 0.0
            out = np.flatnonzero((values < lo - slack_lo) | (values > hi + slack_hi))
            if out.size:
                r = int(out[0])
                raise TelemetryError(
                    f"{source}: channel '{name}', {where(r)}: {raw[r]:g} {unit} is outside the physical range "
                    f"[{lo:g}, {hi:g}] {si_unit}")
            si[name] = values
        dt = np.diff(si["t"])
        bad = np.flatnonzero(dt <= 0)
        if bad.size:
            r = int(bad[0]) + 1
            raise TelemetryError(f"{source}: channel 't', {where(r)}: time does not increase ({si['t'][r - 1]:g} then {si['t'][r]:g} s)")
        filled = tuple(c for c in CHANNELS if c not in si)
        for c in filled:
            si[c] = np.zeros(len(df))
        if "Fy" not in filled:
            _check_lateral_signs(si, source, where)
        return cls(pd.DataFrame(si, columns=list(CHANNELS)), source=source, filled=filled)

    # -- use -----------------------------------------------------------------
    @property
    def t(self) -> np.ndarray:
        return self.data["t"].to_numpy()

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def channels_si(self) -> dict[str, np.ndarray]:
        """`t` and the input channels by name, contiguous float64: what the core's steppers run on."""
        return {c: np.ascontiguousarray(self.data[c].to_numpy(dtype=float)) for c in CHANNELS}

    def to_dataframe(self) -> pd.DataFrame:
        """The channels in the units written to files, with `name[unit]` labels."""
        out = {}
        for c in CHANNELS:
            unit = WRITE_UNITS[c]
            out[f"{c}[{unit}]"] = to_si(self.data[c].to_numpy(), CHANNELS[c][0], "degC" if unit == "degC" else unit)
        return pd.DataFrame(out)

    def write(self, path: str | Path) -> Path:
        """CSV or Parquet (units in the names and in the schema metadata),
        written to a temporary name and then renamed."""
        path = Path(path)
        df = self.to_dataframe()
        suffix = path.suffix.lower()
        if suffix not in (".csv", ".parquet", ".pq"):
            raise TelemetryError(f"{path}: unknown telemetry format '{suffix}' (use .csv or .parquet)")
        path.parent.mkdir(parents=True, exist_ok=True)
        with written_whole(path) as tmp:
            if suffix == ".csv":
                df.to_csv(tmp, index=False, float_format="%.9g")
            else:
                import pyarrow as pa
                import pyarrow.parquet as pq

                table = pa.Table.from_pandas(df, preserve_index=False)
                units = {c: WRITE_UNITS[c] for c in CHANNELS}
                table = table.replace_schema_metadata({**(table.schema.metadata or {}), b"tirelab.units": json.dumps(units).encode()})
                pq.write_table(table, tmp)
        return path

    def __len__(self) -> int:
        return len(self.data)

    def __repr__(self) -> str:
        return f"Telemetry({self.source!r}, {len(self)} rows, {self.duration:.2f} s)"


def _check_lateral_signs(si: dict[str, np.ndarray], source: str, where) -> None:
    """Refuses a file whose lateral signs disagree with the ISO signs of
    docs/conventions.md over nearly the whole run: on the rows that carry a
    clear lateral force, Fy should have the sign of -(K_ALPHA alpha +
    K_GAMMA gamma) Fz. Names the channel whose flip would make them agree.
    Real files pass: the evidence must hold on SIGN_CHECK_SHARE of at least
    SIGN_CHECK_MIN_ROWS rows."""
    fz, fy, alpha, gamma = si["Fz"], si["Fy"], si["slip_angle"], si["camber"]
    rows = np.flatnonzero((fz > SIGN_CHECK_MIN_FZ) & (np.abs(fy) > SIGN_CHECK_MIN_FY_RATIO * np.abs(fz)))
    if rows.size < SIGN_CHECK_MIN_ROWS:
        return
    fy, alpha, gamma = fy[rows], alpha[rows], gamma[rows]

    def agreement(s_fy=1.0, s_alpha=1.0, s_gamma=1.0) -> float:
        expected = -(K_ALPHA * s_alpha * alpha + K_GAMMA * s_gamma * gamma)
        return float(np.mean(np.sign(s_fy * fy) == np.sign(expected)))

    if agreement() > 1 - SIGN_CHECK_SHARE:
        return
    flips = {"Fy": agreement(s_fy=-1), "camber": agreement(s_gamma=-1), "slip_angle": agreement(s_alpha=-1)}
    best = max(flips.values())
    suspects = [c for c, a in flips.items() if a >= SIGN_CHECK_SHARE and a >= best - 0.02]
    if not suspects:
        return  # inconsistent, but no single flipped channel explains it: not clear evidence
    named = " or ".join(f"'{c}'" for c in suspects)
    raise TelemetryError(
        f"{source}: lateral signs: channel {named} looks flipped: Fy disagrees in sign with "
        f"-({K_ALPHA:g} slip_angle + {K_GAMMA:g} camber) Fz (ISO signs, docs/conventions.md) on "
        f"{100 * (1 - agreement()):.0f} % of the {rows.size} rows with a lateral force, from {where(int(rows[0]))}")
