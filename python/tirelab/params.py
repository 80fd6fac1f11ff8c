"""Parameter sets as data: YAML files with a unit on every dimensional
number and a source on every section, validated on load (pydantic), with
`base:` inheritance; tires and bikes are both such sets. Every failure is a
one-line ParameterError naming the file and the key."""

from __future__ import annotations

import copy
import math
from functools import partial
from importlib import resources
from pathlib import Path
from typing import Annotated, ClassVar

import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError

from .errors import ParameterError, one_line
from .units import quantity_to_si, unit_hint


def quantity(text, si_unit: str) -> float:
    if isinstance(text, float) and not math.isfinite(text):
        raise ValueError(f"{text} is not a finite number")
    try:
        value = quantity_to_si(text, si_unit)
    except ValueError as e:
        unit = str(text).split(maxsplit=1)[1] if isinstance(text, str) and " " in text.strip() else ""
        raise ValueError(f"{e}{unit_hint(unit, si_unit)}") from None
    if not math.isfinite(value):
        raise ValueError(f"'{text}' is not a finite number")
    return value


def si_field(unit: str):
    return BeforeValidator(partial(quantity, si_unit=unit))


Length = Annotated[float, si_field("m"), Field(gt=0)]
Angle = Annotated[float, si_field("rad")]
Temperature = Annotated[float, si_field("K"), Field(gt=0)]
Pressure = Annotated[float, si_field("Pa")]
Volume = Annotated[float, si_field("m^3"), Field(gt=0)]
Density = Annotated[float, si_field("kg/m^3"), Field(gt=0)]
Force = Annotated[float, si_field("N"), Field(gt=0)]
Stiffness = Annotated[float, si_field("N/m"), Field(ge=0)]
HeatTransfer = Annotated[float, si_field("W/(m^2*K)"), Field(ge=0)]
Speed = Annotated[float, si_field("m/s"), Field(gt=0)]
Source = Annotated[str, Field(min_length=3)]
# Of the bikes (any sign where it says nothing).
Distance = Annotated[float, si_field("m")]
Point = tuple[Distance, Distance]
NonNegativeLength = Annotated[float, si_field("m"), Field(ge=0)]
Mass = Annotated[float, si_field("kg"), Field(gt=0)]
MomentOfInertia = Annotated[float, si_field("kg*m^2")]
LinearRate = Annotated[float, si_field("N/m"), Field(gt=0)]
LinearDamping = Annotated[float, si_field("N*s/m"), Field(ge=0)]
ForceValue = Annotated[float, si_field("N"), Field(ge=0)]
Torque = Annotated[float, si_field("N*m"), Field(gt=0)]
Area = Annotated[float, si_field("m^2"), Field(ge=0)]


class Spec(BaseModel):
    # allow_inf_nan=False: `.nan`, `.inf` or `1e400 mm` are refused by key, and nothing non-finite reaches the core.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def deep_merge(base: dict, top: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in top.items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def format_errors(err: ValidationError, where: str) -> str:
    first = err.errors()[0]
    key = ".".join(str(p) for p in first["loc"]) or "(top level)"
    msg = first["msg"].removeprefix("Value error, ")
    more = f" (and {err.error_count() - 1} more)" if err.error_count() > 1 else ""
    return one_line(f"{where}: key '{key}': {msg}{more}")


def _duplicate_key(node, path: str = "") -> str | None:
    """The first key given twice in a mapping of the YAML node tree (PyYAML
    keeps the last silently): "line 8, column 1: key 'window' given twice
    (first on line 3)", with the dotted key of a nested mapping."""
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, int] = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            dotted = f"{path}.{key}" if path else str(key)
            if key is not None:
                line = key_node.start_mark.line + 1
                if key in seen:
                    return (f"line {line}, column {key_node.start_mark.column + 1}: key '{dotted}' given twice "
                            f"(first on line {seen[key]})")
                seen[key] = line
            found = _duplicate_key(value_node, dotted)
            if found:
                return found
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            found = _duplicate_key(item, f"{path}.{i}")
            if found:
                return found
    return None


def read_yaml(path: Path, kind: str) -> dict:
    """The mapping of a YAML file; every failure a one-line ParameterError naming the file."""
    if path.is_dir():
        raise ParameterError(f"{path}: is a folder, not a {kind} YAML file")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise ParameterError(f"{path}: cannot read ({e.strerror or e})") from None
    cached = _PARSED.get(data)
    if cached is not None:
        return copy.deepcopy(cached)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ParameterError(f"{path}: not a UTF-8 text file (byte 0x{data[e.start]:02x} at offset {e.start}); "
                             "save it as UTF-8") from None
    loader = None
    try:
        loader = yaml.SafeLoader(text)
        node = loader.get_single_node()
        duplicate = _duplicate_key(node)
        if duplicate:
            raise ParameterError(f"{path}, {duplicate}")
        raw = loader.construct_document(node) if node is not None else None
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        at = f", line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = e.problem or e.context or "cannot parse"
        context = f" ({e.context})" if e.context and e.problem else ""
        raise ParameterError(one_line(f"{path}{at}: not valid YAML: {problem}{context}")) from None
    except yaml.YAMLError as e:
        raise ParameterError(one_line(f"{path}: not valid YAML: {e}")) from None
    finally:
        if loader is not None:
            loader.dispose()
    if not isinstance(raw, dict):
        raise ParameterError(f"{path}: expected a mapping of keys at the top level")
    if len(_PARSED) >= 256:  # a long-lived process reading many files: forget the oldest
        del _PARSED[next(iter(_PARSED))]
    _PARSED[data] = copy.deepcopy(raw)
    return raw


#: The mappings of the files read whole, by their bytes (a study loads the same
#: bike and tire files for every case; parsing them is the slow part).
_PARSED: dict[bytes, dict] = {}


class ParameterSet:
    """A validated parameter set of one `KIND` (its pydantic `SPEC`, its
    shipped files in `data/FOLDER/`)."""

    KIND: ClassVar[str]
    FOLDER: ClassVar[str]
    SPEC: ClassVar[type[Spec]]

    def __init__(self, raw: dict, where: str = "<dict>", folder: Path | None = None):
        try:
            self.spec = self.SPEC.model_validate(raw)
        except ValidationError as e:
            raise ParameterError(format_errors(e, where)) from None
        self.raw = raw
        self.where = where
        self.folder = folder or Path.cwd()

    @classmethod
    def shipped(cls) -> Path:
        return Path(str(resources.files("tirelab") / "data" / cls.FOLDER))

    @classmethod
    def names(cls) -> list[str]:
        return sorted(p.stem for p in cls.shipped().glob("*.yaml"))

    @classmethod
    def load(cls, name_or_path: str | Path):
        """A shipped set by name, or a YAML file. A file may start from
        another with `base:`: a shipped set by name, or a YAML path,
        relative to the folder of the file that names it; it then changes
        only some keys."""
        path = Path(name_or_path)
        shipped = cls.shipped() / f"{name_or_path}.yaml"
        if not path.exists() and len(path.parts) == 1 and (not path.suffix or shipped.is_file()):
            path = shipped
            if not path.exists():
                raise ParameterError(f"unknown {cls.KIND} '{name_or_path}'; shipped {cls.KIND}s: {', '.join(cls.names())}")
        if not path.exists():
            raise ParameterError(f"{path}: no such {cls.KIND} file")
        raw = cls._merged(path, ())
        return cls(raw, where=str(path), folder=path.parent)

    @classmethod
    def _merged(cls, path: Path, chain: tuple[Path, ...]) -> dict:
        """The mapping of `path` over those of its bases; `chain` the files
        that named it, to refuse a cycle."""
        real = path.resolve()
        if real in chain:
            files = " -> ".join(str(p) for p in (*chain[chain.index(real):], real))
            raise ParameterError(f"{chain[-1]}: key 'base': the bases form a cycle ({files})")
        raw = read_yaml(path, cls.KIND)
        if "base" not in raw:
            return raw
        base_path = cls._base_path(raw.pop("base"), path)
        base = cls._merged(base_path, (*chain, real))
        cls(base, where=str(base_path), folder=base_path.parent)  # a base is a set of its own: its errors name its file
        return deep_merge(base, raw)

    @classmethod
    def _base_path(cls, base, path: Path) -> Path:
        """The file `base:` names in the YAML `path`: a path (relative to
        the folder of `path`), or the name of a shipped set."""
        if not isinstance(base, str) or not base.strip():
            raise ParameterError(f"{path}: key 'base': expected the name of a shipped {cls.KIND} or a YAML path, "
                                 f"not {base!r}")
        given = Path(base)
        local = given if given.is_absolute() else path.parent / given
        if local.is_file():
            return local
        if not given.suffix and local.with_suffix(".yaml").is_file():
            return local.with_suffix(".yaml")
        shipped = cls.shipped() / f"{given.name}.yaml"
        if len(given.parts) == 1 and not given.suffix and shipped.is_file():
            return shipped
        raise ParameterError(f"{path}: key 'base': unknown {cls.KIND} '{base}' (neither a file {local} nor a shipped "
                             f"{cls.KIND}: {', '.join(cls.names())})")

    @property
    def name(self) -> str:
        return self.spec.name

    def override(self, changes: dict):
        """A copy with dotted keys replaced, e.g. {"window.lower": "85 degC"}."""
        raw = copy.deepcopy(self.raw)
        for dotted, value in changes.items():
            node = raw
            *path, last = dotted.split(".")
            for key in path:
                if not isinstance(node.get(key), dict):
                    raise ParameterError(f"{self.where}: override '{dotted}': no section '{key}'")
                node = node[key]
            node[last] = value
        return type(self)(raw, where=f"{self.where} (overridden)", folder=self.folder)
