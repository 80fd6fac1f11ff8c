"""TYDEX / ADAMS `.tir` tire property files: read, validate, write.

A file is a list of `[SECTION]`s of `KEY = value $comment` lines. Values are
kept per section in file order so that a file written back reads the same.
The `[UNITS]` section is honoured: dimensional keys are converted to SI on
read (the Magic Formula coefficients themselves are dimensionless, as in
MF-Tyre), and files are written in SI with an SI `[UNITS]` section.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from . import _core
from .errors import ParameterError
from .files import written_whole
from .units import ureg

# Dimension of every key that has one: length L, force F, mass M, time T, angle A.
DIMENSIONS = {
    **dict.fromkeys(["UNLOADED_RADIUS", "WIDTH", "RIM_RADIUS", "RIM_WIDTH", "BOTTOM_OFFST", "ROAD_INCREMENT",
                     "ELLIPS_MAX_STEP"], "L"),
    **dict.fromkeys(["LONGVL", "VXLOW"], "L/T"),
    **dict.fromkeys(["FNOMIN", "FZMIN", "FZMAX", "Q_FYS1", "Q_FYS2", "Q_FYS3"], "F"),
    **dict.fromkeys(["VERTICAL_STIFFNESS", "BOTTOM_STIFF", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS"], "F/L"),
    "YAW_STIFFNESS": "F*L/A",
    "VERTICAL_DAMPING": "F*T/L",
    **dict.fromkeys(["INFLPRES", "NOMPRES", "PRESMIN", "PRESMAX"], "F/L^2"),
    **dict.fromkeys(["ALPMIN", "ALPMAX", "CAMMIN", "CAMMAX"], "A"),
    **dict.fromkeys(["MASS", "BELT_MASS", "MBELT"], "M"),
    **dict.fromkeys(["IXX", "IYY", "BELT_IXX", "BELT_IYY"], "M*L^2"),
    "GRAVITY": "L/T^2",
    "HMAX_LOCAL": "T",
    "TIME_SWITCH_INTEG": "T",
}
SI_UNITS = {"LENGTH": "meter", "FORCE": "newton", "ANGLE": "radians", "MASS": "kg", "TIME": "second"}
_UNIT_ALIASES = {"radians": "radian", "degrees": "degree", "kg": "kilogram", "mm": "millimeter", "cm": "centimeter",
                 "km": "kilometer", "kn": "kilonewton", "n": "newton", "lbf": "pound_force", "lbm": "pound",
                 "in": "inch", "ft": "foot", "s": "second", "sec": "second", "ms": "millisecond", "g": "gram",
                 "mile": "mile", "hour": "hour", "h": "hour"}
_BASE = {"LENGTH": "m", "FORCE": "N", "ANGLE": "rad", "MASS": "kg", "TIME": "s"}
_LETTER = {"L": "LENGTH", "F": "FORCE", "A": "ANGLE", "M": "MASS", "T": "TIME"}

# Keys that tirelab reads and keys that a .tir file may carry for other tools
# (dynamics, road enveloping, turn slip, ADAMS switches): kept and written
# back, not used. Anything else is an error, so that a misspelt key is caught.
USED = {name.upper() for name in _core.mf_parameter_names()}
KNOWN_UNUSED = {
    "FILE_TYPE", "FILE_VERSION", "FILE_FORMAT", "TYRESIDE", "ROAD_INCREMENT", "ROAD_DIRECTION",
    "PROPERTY_FILE_FORMAT", "USER_SUB_ID", "N_TIRE_STATES", "USE_MODE", "HMAX_LOCAL", "TIME_SWITCH_INTEG",
    "MASS", "IXX", "IYY", "BELT_MASS", "BELT_IXX", "BELT_IYY", "GRAVITY", "MBELT",
    "YAW_STIFFNESS", "FREQ_LONG", "FREQ_LAT", "FREQ_YAW", "FREQ_WINDUP", "DAMP_LONG", "DAMP_LAT", "DAMP_YAW",
    "DAMP_WINDUP", "DAMP_RESIDUAL", "DAMP_VLOW", "Q_BVX", "Q_BVT", "PCMZ1", "ELLIPS_SHIFT", "ELLIPS_LENGTH",
    "ELLIPS_HEIGHT", "ELLIPS_ORDER", "ELLIPS_MAX_STEP", "ELLIPS_NWIDTH", "ELLIPS_NLENGTH", "ENV_C1", "ENV_C2",
    "LSGKP", "LSGAL", "LGYR", "LGAX", "LGAY", "LGAZ", "LMP", "PTX1", "PTX2", "PTX3", "PTY1", "PTY2", "QTZ1",
    "PDXP1", "PDXP2", "PDXP3", "PKYP1", "PDYP1", "PDYP2", "PDYP3", "PDYP4", "PHYP1", "PHYP2", "PHYP3", "PHYP4",
    "PECP1", "PECP2", "QDTP1", "QCRP1", "QCRP2", "QBRP1", "QDRP1", "PHY3",
}
REQUIRED = ("FITTYP", "UNLOADED_RADIUS", "WIDTH", "FNOMIN", "VERTICAL_STIFFNESS", "NOMPRES", "INFLPRES", "LONGVL",
            "PCX1", "PDX1", "PKX1", "PCY1", "PDY1", "PKY1", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS")
# Keys that must be finite and positive for the model to be defined.
POSITIVE = ("UNLOADED_RADIUS", "WIDTH", "FNOMIN", "VERTICAL_STIFFNESS", "NOMPRES", "INFLPRES", "LONGVL", "VXLOW",
            "LFZO", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS", "Q_RE0")
RANGES = (("FZMIN", "FZMAX"), ("KPUMIN", "KPUMAX"), ("ALPMIN", "ALPMAX"), ("CAMMIN", "CAMMAX"),
          ("PRESMIN", "PRESMAX"))

_LINE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*?)\s*$")


@dataclass
class TirFile:
    """The sections of a `.tir` file, values in SI; `source` names where it came from."""

    sections: dict[str, dict[str, float | str]] = field(default_factory=dict)
    source: str = "<memory>"
    # Lines of table sections such as [SHAPE], kept verbatim.
    tables: dict[str, list[str]] = field(default_factory=dict)

    @classmethod
    def read(cls, path: str | Path) -> "TirFile":
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError as e:
            raise ParameterError(f"{path}: cannot read ({e.strerror})") from None
        return cls.parse(text, str(path))

    @classmethod
    def parse(cls, text: str, source: str = "<text>") -> "TirFile":
        tir = cls(source=source)
        section = None
        where = {}
        for n, raw in enumerate(text.splitlines(), start=1):
            line = raw.split("$", 1)[0].split("!", 1)[0].rstrip()
            if not line.strip():
                continue
            head = line.strip()
            if head.startswith("["):
                if not head.endswith("]") or len(head) < 3:
                    raise ParameterError(f"{source}, line {n}: malformed section header {head!r}")
                section = head[1:-1].strip().upper()
                tir.sections.setdefault(section, {})
                continue
            if section is None:
                raise ParameterError(f"{source}, line {n}: a value before the first [SECTION]")
            m = _LINE.match(line)
            if not m:
                if section == "SHAPE" or head.startswith("{") or _is_table_row(head):
                    tir.tables.setdefault(section, []).append(head)
                    continue
                raise ParameterError(f"{source}, line {n}, [{section}]: cannot read {head!r} (expected KEY = value)")
            key, value = m.group(1).upper(), m.group(2)
            # [UNITS] has its own names (MASS is also an [INERTIA] key).
            scope = "UNITS" if section == "UNITS" else ""
            if (scope, key) in where:
                raise ParameterError(f"{source}, line {n}, [{section}] {key}: given twice "
                                     f"(first on line {where[scope, key]})")
            where[scope, key] = n
            tir.sections[section][key] = _value(value, source, n, section, key)
        tir._to_si()
        tir.validate()
        return tir

    def _to_si(self):
        units = self.sections.get("UNITS", {})
        factor = {}
        for name, si in _BASE.items():
            given = str(units.get(name, SI_UNITS[name])).strip().lower()
            unit = _UNIT_ALIASES.get(given, given)
            try:
                factor[name] = float(ureg.Quantity(1.0, unit).to(si).magnitude)
            except Exception:
                raise ParameterError(f"{self.source}, [UNITS] {name}: unknown unit {given!r}") from None
        for section, values in self.sections.items():
            for key, v in values.items():
                dim = DIMENSIONS.get(key) if section != "UNITS" else None
                if dim and isinstance(v, float):
                    values[key] = v * _dimension_factor(dim, factor)
        if "UNITS" in self.sections:
            self.sections["UNITS"] = dict(SI_UNITS)

    def flat(self) -> dict[str, float | str]:
        """Every key of the file but those of [UNITS] (all in SI after reading)."""
        return {k: v for s, values in self.sections.items() if s != "UNITS" for k, v in values.items()}

    def __getitem__(self, key: str):
        flat = self.flat()
        if key not in flat:
            raise ParameterError(f"{self.source}: no key {key}")
        return flat[key]

    def section_of(self, key: str) -> str | None:
        return next((s for s, values in self.sections.items() if key in values and s != "UNITS"), None)

    def validate(self):
        """Every problem of the file at once, each named by section and key."""
        problems = []
        flat = self.flat()

        def name(key):
            return f"[{self.section_of(key) or '?'}] {key}"

        for section, values in self.sections.items():
            for key in values:
                if section == "UNITS":
                    if key not in SI_UNITS:
                        problems.append(f"[UNITS] {key}: unknown key")
                elif key not in USED and key not in KNOWN_UNUSED:
                    problems.append(f"[{section}] {key}: unknown key")
        fit = flat.get("FITTYP")
        if isinstance(fit, float) and int(fit) not in (61, 62):
            kind = "MF 5.2" if int(fit) in (6, 21) else f"FITTYP {int(fit)}"
            raise ParameterError(f"{self.source}: {name('FITTYP')}: {kind} is not supported "
                                 "(tirelab reads MF 6.1 = 61 and MF 6.2 = 62)")
        for key in REQUIRED:
            if key not in flat:
                problems.append(f"{key}: missing")
        for key in flat:
            if key in USED and not isinstance(flat[key], float):
                problems.append(f"{name(key)}: must be a number, not {flat[key]!r}")
        if problems:
            raise ParameterError(f"{self.source}: " + "; ".join(problems))
        for key in POSITIVE:
            if key in flat and not (math.isfinite(flat[key]) and flat[key] > 0):
                problems.append(f"{name(key)}: must be positive, is {flat[key]:g}")
        for lo, hi in RANGES:
            if lo in flat and hi in flat and not flat[lo] < flat[hi]:
                problems.append(f"{name(lo)}/{hi}: the minimum {flat[lo]:g} is not below the maximum {flat[hi]:g}")
        for key, v in flat.items():
            if isinstance(v, float) and not math.isfinite(v):
                problems.append(f"{name(key)}: not a finite number")
        problems += [p for p in _coefficient_checks(flat, name) if p not in problems]
        if problems:
            raise ParameterError(f"{self.source}: " + "; ".join(problems))

    def model_params(self) -> dict[str, float]:
        """The coefficients the Magic Formula core reads."""
        return {k: v for k, v in self.flat().items() if k in USED}

    def write(self, path: str | Path) -> Path:
        """Writes the file in SI units; atomically (temporary name, then rename)."""
        path = Path(path)
        lines = []
        sections = dict(self.sections)
        sections.setdefault("UNITS", dict(SI_UNITS))
        order = ["MDI_HEADER", "UNITS"] + [s for s in sections if s not in ("MDI_HEADER", "UNITS")]
        for section in order:
            if section not in sections:
                continue
            lines.append(f"[{section}]")
            for key, v in sections[section].items():
                lines.append(f"{key:<25}= {_format(v)}")
            lines.extend(self.tables.get(section, []))
        for section, rows in self.tables.items():
            if section not in sections:
                lines.append(f"[{section}]")
                lines.extend(rows)
        with written_whole(path) as tmp:
            tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return path


def _is_table_row(text: str) -> bool:
    try:
        [float(x) for x in text.split()]
        return True
    except ValueError:
        return False


def _value(text: str, source: str, n: int, section: str, key: str) -> float | str:
    text = text.strip()
    if text.startswith("'") or text.startswith('"'):
        if len(text) < 2 or text[-1] != text[0]:
            raise ParameterError(f"{source}, line {n}, [{section}] {key}: unterminated string {text}")
        return text[1:-1].strip()
    try:
        return float(text.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise ParameterError(f"{source}, line {n}, [{section}] {key}: {text!r} is not a number") from None


def _dimension_factor(dim: str, factor: dict[str, float]) -> float:
    out = 1.0
    num, _, den = dim.partition("/")
    for part, sign in ((num, 1), (den, -1)):
        for term in filter(None, part.split("*")):
            letter, _, power = term.partition("^")
            out *= factor[_LETTER[letter]] ** (sign * int(power or 1))
    return out


def _format(v) -> str:
    return f"'{v}'" if isinstance(v, str) else repr(float(v)) if v != int(v) or abs(v) >= 1e16 else str(int(v))


def _coefficient_checks(flat: dict, name) -> list[str]:
    """The signs the Magic Formula needs of its coefficients (the `(> 0)` and
    `(<= 1)` checks of MFeval's solver on Pacejka's equations 4.E11-4.E44,
    ISO signs), over the load range: each problem names the key and its value.
    Curvatures above 1 away from the nominal load are clamped at run time, as
    MF-Tyre does; at the nominal load and zero camber they are refused."""
    problems = []

    def get(key, default=0.0):
        v = flat.get(key, default)
        return v if isinstance(v, float) and math.isfinite(v) else default

    def given(*keys):
        return ", ".join(f"{k} = {get(k):g}" for k in keys)

    f0 = get("FNOMIN", 1.0) * get("LFZO", 1.0)
    fzmax = get("FZMAX", 2 * f0)
    loads = [fz for fz in (0.25 * f0, f0, min(2 * f0, fzmax)) if fz > 0] or [f0]
    lmux, lmuy = get("LMUX", 1.0), get("LMUY", 1.0)
    if not get("PCX1") * get("LCX", 1.0) > 0:
        problems.append(f"{name('PCX1')} = {get('PCX1'):g}: the shape factor Cx must be > 0 (4.E11)")
    if not get("PCY1") * get("LCY", 1.0) > 0:
        problems.append(f"{name('PCY1')} = {get('PCY1'):g}: the shape factor Cy must be > 0 (4.E21)")
    if "QCZ1" in flat and not get("QCZ1") > 0:
        problems.append(f"{name('QCZ1')} = {get('QCZ1'):g}: the trail shape factor Ct must be > 0 (4.E41)")
    # Each load-dependent check reports its first failing load only.
    by_load = [
        (lambda dfz: (get("PDX1") + get("PDX2") * dfz) * lmux > 0,
         f"{name('PDX1')}/PDX2 ({given('PDX1', 'PDX2')}): the longitudinal friction mux must be > 0 (4.E13"),
        (lambda dfz: (get("PDY1") + get("PDY2") * dfz) * lmuy > 0,
         f"{name('PDY1')}/PDY2 ({given('PDY1', 'PDY2')}): the lateral friction muy must be > 0 (4.E23"),
        (lambda dfz: "QBZ1" not in flat or get("QBZ1") + get("QBZ2") * dfz + get("QBZ3") * dfz ** 2 > 0,
         f"{name('QBZ1')}/QBZ2/QBZ3 ({given('QBZ1', 'QBZ2', 'QBZ3')}): the trail stiffness factor Bt must be > 0 "
         "(4.E40"),
    ]
    for ok, problem in by_load:
        bad = next((fz for fz in loads if not ok((fz - f0) / f0)), None)
        if bad is not None:
            problems.append(f"{problem}, at Fz = {bad:.0f} N)")
    # The curvature at the nominal load and zero camber, on either side of the peak (sign of the slip).
    for key, side, scale, what, eq in (("PEX1", "PEX4", "LEX", "longitudinal curvature Ex", "4.E14"),
                                       ("PEY1", "PEY3", "LEY", "lateral curvature Ey", "4.E24")):
        e = max(get(key) * (1 - get(side) * sign) * get(scale, 1.0) for sign in (1.0, -1.0))
        if e > 1:
            problems.append(f"{name(key)}/{side} ({given(key, side)}): the {what} = {e:.3g} at the nominal load "
                            f"must be <= 1 ({eq})")
    if get("PKX1") == 0:
        problems.append(f"{name('PKX1')} = 0: the longitudinal slip stiffness must not be 0 (4.E15)")
    if not get("PKY1") < 0:
        problems.append(f"{name('PKY1')} = {get('PKY1'):g}: the cornering stiffness must be < 0 in ISO signs "
                        "(a positive slip angle gives a negative Fy; 4.E25)")
    return list(dict.fromkeys(problems))
