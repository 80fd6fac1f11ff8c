"""Units: one pint registry, `name[unit]` column labels and quantity strings."""

from __future__ import annotations

import re
from functools import lru_cache

import numpy as np
import pint



def _registry() -> pint.UnitRegistry:
    """pint's registry, from its parsed definitions cached on disk when the
    user's cache folder takes them (0.8 s less at every start: each CLI
    command, each study worker)."""
    try:
        return pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # no writable cache folder: parse the definitions
        return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


ureg = _registry()
if "percent" not in ureg:  # newer pints define it (and a cached registry may hold it)
    ureg.define("percent = 0.01 = %")

_LABEL = re.compile(r"^\s*([^\[\]]+?)\s*\[([^\[\]]*)\]\s*$")
_DIMENSIONLESS = {"-", "1", ""}


def split_label(label: str) -> tuple[str, str | None]:
    """`"vx[km/h]"` -> `("vx", "km/h")`; a label without brackets -> (label, None)."""
    m = _LABEL.match(str(label))
    if m is None:
        return str(label).strip(), None
    return m.group(1), m.group(2).strip()


@lru_cache(maxsize=256)
def parse_unit(unit: str) -> pint.Unit:
    """A pint unit from its text; `-`, `1` and the empty string mean dimensionless."""
    if unit.strip() in _DIMENSIONLESS:
        return ureg.dimensionless
    return ureg.Unit(unit)


def to_si(values, unit: str, si_unit: str) -> np.ndarray:
    """Converts `values` given in `unit` to `si_unit`; raises ValueError when
    the unit is unknown or of another dimension."""
    try:
        src = parse_unit(unit)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AssertionError, ValueError) as e:
        raise ValueError(f"unknown unit '{unit}'") from e
    dst = parse_unit(si_unit)
    q = ureg.Quantity(np.asarray(values, dtype=float), src)
    try:
        return np.asarray(q.to(dst).magnitude, dtype=float)
    except pint.errors.DimensionalityError as e:
        raise ValueError(f"unit '{unit}' is not a unit of {dst.dimensionality}") from e


def quantity_to_si(text, si_unit: str) -> float:
    """`"1.9 bar"` -> 190000.0 for si_unit 'Pa'. A bare number is accepted
    only for dimensionless quantities."""
    dst = parse_unit(si_unit)
    if isinstance(text, bool):
        raise ValueError("expected a quantity, got a boolean")
    if isinstance(text, (int, float)):
        if dst.dimensionless:
            return float(text)
        raise ValueError(f"'{text}' needs a unit (of {dst.dimensionality}), e.g. '{text} {si_unit}'")
    return _text_to_si(str(text), si_unit)


@lru_cache(maxsize=4096)
def _text_to_si(text: str, si_unit: str) -> float:
    """`quantity_to_si` of a string, remembered: parameter files and
    studies give the same few hundred strings again and again, and pint's
    parser is the slow part of loading them."""
    dst = parse_unit(si_unit)
    try:
        q = ureg.Quantity(text)
    except Exception as e:  # pint raises several exception types on bad text
        raise ValueError(f"cannot read '{text}' as a quantity") from e
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(float(q), ureg.dimensionless)
    if q.dimensionless and not dst.dimensionless:
        raise ValueError(f"'{text}' needs a unit (of {dst.dimensionality}), e.g. '{text} {si_unit}'")
    try:
        return float(q.to(dst).magnitude)
    except pint.errors.DimensionalityError as e:
        unit = re.sub(r"^\s*[-+0-9.eE]+\s*", "", str(text))
        raise ValueError(f"'{text}' is not a quantity of {dst.dimensionality}{unit_hint(unit, si_unit)}") from e


#: What a dimensional argument takes: a pint quantity, a string with a unit, or a number in SI units.
Quantity = pint.Quantity | str | float

#: Bare numbers for a temperature below this are surely not kelvin (-123 degC).
COLDEST_KELVIN = 150.0


def si(value, unit: str, name: str, *, positive: bool = False):
    """A dimensional argument at the Python door, in the SI `unit`: a pint
    quantity, a string with a unit (`"80 degC"`, `"60 km/h"`), or a bare
    number, taken as SI. A bare temperature below COLDEST_KELVIN is refused as
    surely a mistake (80 meant as degC). Arrays pass element-wise. Raises
    ParameterError naming `name`; `positive` also refuses values <= 0 and
    non-finite ones."""
    from .errors import ParameterError

    dst = parse_unit(unit)
    if isinstance(value, bool) or value is None:
        raise ParameterError(f"{name} = {value!r}: expected a quantity in {unit}")
    try:
        if isinstance(value, pint.Quantity):
            out = np.asarray(value.to(dst).magnitude, dtype=float)
        elif isinstance(value, str):
            out = np.asarray(quantity_to_si(value, unit))
        else:
            out = np.asarray(value, dtype=float)
            if dst == ureg.kelvin and np.any(out < COLDEST_KELVIN):
                raise ValueError(f"a bare number is kelvin, and {np.min(out):g} K is surely a mistake: "
                                 f"write it with its unit, e.g. '{np.min(out):g} degC'")
    except pint.errors.DimensionalityError:
        raise ParameterError(f"{name} = {value!r}: not a quantity of {dst.dimensionality}") from None
    except (ValueError, TypeError) as e:
        raise ParameterError(f"{name} = {value!r}: {e}") from None
    for bad, what in ((~np.isfinite(out), "must be finite"), (positive & ~(out > 0), "must be positive")):
        if np.any(bad):
            if out.ndim == 0:
                raise ParameterError(f"{name} = {value!r}: {what}")
            row = int(np.flatnonzero(bad.ravel())[0])
            raise ParameterError(f"{name}: {out.ravel()[row]:g} at row {row}: {what}")
    return float(out) if out.ndim == 0 else out


#: Temperature units that pint reads as something else (C is the coulomb, F the farad), and what to write.
_TEMPERATURE_HINTS = {"C": ("coulomb", "degC"), "F": ("farad", "degF"), "deg C": ("degree coulomb", "degC"),
                      "deg F": ("degree farad", "degF"), "c": ("the speed of light", "degC"),
                      "f": ("femto", "degF")}


def unit_hint(unit, si_unit: str) -> str:
    """A hint to append to a unit error: `" (pint reads 'C' as coulomb: write 'degC')"`
    for a temperature given in C or F; "" otherwise."""
    hint = _TEMPERATURE_HINTS.get(str(unit).strip())
    if hint is None or parse_unit(si_unit) != ureg.kelvin:
        return ""
    return f" (pint reads '{str(unit).strip()}' as {hint[0]}: write '{hint[1]}')"
