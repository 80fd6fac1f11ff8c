"""The CSV (and text) exports of logger software: MoTeC i2, AiM Race
Studio, 2D Analyzer and plain tables. What is found, not assumed: the
encoding (BOM, UTF-16, UTF-8, else Windows-1252), the delimiter (tab,
semicolon, bar or comma: the one that splits the data rows evenly), the
decimal mark (a comma when the delimiter is not one and the numbers carry
it), the metadata lines above the table (`"Venue","Mugello"`), the header
row, and a units row under it or units in the header (`Speed [km/h]`,
`Speed (km/h)`). Blank cells are missing values (NaN)."""

from __future__ import annotations

import csv
import io
import re
from pathlib import Path

import numpy as np

from ..errors import LoggerError
from .log import Log, channel, check_times, read_bytes, si_of

DELIMITERS = ("\t", ";", "|", ",")
_NUMBER = re.compile(r"^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$")
_COMMA_DECIMAL = re.compile(r"^[+-]?\d*,\d+([eE][+-]?\d+)?$")
_CLOCK = re.compile(r"^(\d+):(\d{1,2}(?:[.,]\d*)?)$|^(\d+):(\d{1,2}):(\d{1,2}(?:[.,]\d*)?)$")
_UNIT_IN_LABEL = re.compile(r"^(.*?)\s*[\[(]([^\[\]()]*)[\])]\s*$")
TIME_NAMES = {"time", "t", "zeit", "timestamp", "times", "elapsedtime", "sessiontime", "temps"}
#: Formats named by the first metadata line's value.
FORMATS = {"motec csv file": "motec-csv", "aim csv file": "aim-csv"}


def decode(data: bytes, where: str, encoding: str | None = None) -> str:
    if encoding:
        try:
            return data.decode(encoding)
        except (LookupError, UnicodeDecodeError) as e:
            raise LoggerError(f"{where}: cannot decode as {encoding}: {e}") from None
    for bom, enc in ((b"\xef\xbb\xbf", "utf-8-sig"), (b"\xff\xfe", "utf-16"), (b"\xfe\xff", "utf-16")):
        if data.startswith(bom):
            return data.decode(enc, errors="replace")
    head = data[:4096]
    if head.count(b"\x00") > len(head) // 4:  # UTF-16 without a BOM: every other byte of ASCII is 0
        return data.decode("utf-16-le" if head[1:2] == b"\x00" else "utf-16-be", errors="replace")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("cp1252", errors="replace")


def _rows(text: str, delimiter: str) -> list[tuple[int, list[str]]]:
    """(line number, fields) of each non-blank line."""
    out = []
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        fields = next(csv.reader(io.StringIO(line), delimiter=delimiter, skipinitialspace=True), [])
        fields = [f.strip() for f in fields]
        if any(fields):
            out.append((n, fields))
    return out


def _delimiter(text: str, where: str) -> str:
    """The delimiter that splits the last rows (the data) into one same count of 2 or more fields."""
    lines = [ln for ln in text.splitlines() if ln.strip()][-40:]
    if not lines:
        raise LoggerError(f"{where}: the file is empty")
    for d in DELIMITERS:
        counts = [len(next(csv.reader(io.StringIO(ln), delimiter=d), [])) for ln in lines]
        # the last line may be cut short (a truncated file): judged on the others
        body = counts[:-1] if len(counts) > 2 else counts
        if min(body) >= 2 and len(set(body)) == 1:
            return d
    raise LoggerError(f"{where}: no delimiter (tab, ';', '|', ',') splits the last rows into equal columns: "
                      "not a logger CSV export")


def _number(text: str, comma: bool) -> float:  # one cell (a clock time's seconds)
    if comma:
        text = text.replace(",", ".")
    return float(text)


def _is_numeric_row(fields: list[str]) -> bool:
    first = fields[0]
    return bool(_NUMBER.match(first) or _CLOCK.match(first))


def _looks_like_units(fields: list[str]) -> bool:
    cells = [f for f in fields if f]
    return bool(cells) and all(si_of(f) is not None or len(f) <= 6 for f in cells) \
        and sum(si_of(f) is not None for f in cells) >= max(1, len(cells) // 2)


def _clock(text: str, comma: bool) -> float:
    """`m:ss.sss` or `h:mm:ss.sss` -> seconds."""
    m = _CLOCK.match(text)
    if m.group(1) is not None:
        return 60 * int(m.group(1)) + _number(m.group(2), comma)
    return 3600 * int(m.group(3)) + 60 * int(m.group(4)) + _number(m.group(5), comma)


def _first_field(line: str, delimiter: str) -> str:
    return line.split(delimiter, 1)[0].strip().strip('"').strip()


def _table_start(lines: list[str], delimiter: str) -> int:
    """The index of the first line of the numbers: the first non-blank line
    whose first field is a number (or a clock time) after which every
    non-blank line's is too."""
    first = None
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        cell = _first_field(line, delimiter)
        numeric = bool(_NUMBER.match(cell) or _CLOCK.match(cell))
        if numeric and first is None:
            first = i
        elif not numeric:
            first = None  # a text row after numbers: the numbers above were not the table
    return len(lines) if first is None else first


def read(path: str | Path, encoding: str | None = None) -> Log:
    import pandas as pd

    path = Path(path)
    where = str(path)
    text = decode(read_bytes(path), where, encoding)
    delimiter = _delimiter(text, where)
    lines = text.splitlines()
    start = _table_start(lines, delimiter)
    data_lines = [n for n in range(start, len(lines)) if lines[n].strip()]
    if len(data_lines) < 2:
        raise LoggerError(f"{where}: fewer than two rows of numbers under a header")
    above = _rows("\n".join(lines[:start]), delimiter)
    if not above:
        raise LoggerError(f"{where}: no header row above the numbers")
    n = len(next(csv.reader([lines[data_lines[0]]], delimiter=delimiter, skipinitialspace=True)))
    units: list[str] | None = None
    if len(above) >= 2 and len(above[-1][1]) == n and len(above[-2][1]) == n and _looks_like_units(above[-1][1]):
        header_line, header = above[-2]
        units = list(above[-1][1])
        meta_rows = above[:-2]
    else:
        header_line, header = above[-1]
        meta_rows = above[:-1]
    if len(header) != n:
        raise LoggerError(f"{where}: the header (line {header_line}) has {len(header)} fields, the data {n}")
    names, label_units = [], []
    for i, h in enumerate(header):
        m = _UNIT_IN_LABEL.match(h)
        if m and units is None and si_of(m.group(2)) is not None:
            names.append(m.group(1).strip())
            label_units.append(m.group(2).strip())
        else:
            names.append(h or f"column {i + 1}")
            label_units.append("")
    units = units if units is not None else label_units
    names = _unique(names)
    metadata = {}
    for _, fields in meta_rows:
        # key, value(s) and unit, and a second such group after an empty cell (MoTeC's two columns)
        group: list[str] = []
        for f in [*fields, ""]:
            if f:
                group.append(f)
                continue
            if group:
                metadata.setdefault(group[0].rstrip(":").strip(), " ".join(group[1:]))
            group = []
    # The numbers, parsed by pandas' C reader (blank cells NaN); a column with text in it is looked at cell by cell.
    sample = [f.strip() for k in data_lines[:50] for f in next(csv.reader([lines[k]], delimiter=delimiter))]
    comma = delimiter != "," and any(_COMMA_DECIMAL.match(c) for c in sample)
    block = "\n".join(lines[k] for k in data_lines)
    # ragged rows (pandas would pad short ones): counted by their delimiters, confirmed by the csv module
    for r in np.flatnonzero(np.array([lines[k].count(delimiter) for k in data_lines]) != n - 1):
        got = len(next(csv.reader([lines[data_lines[r]]], delimiter=delimiter, skipinitialspace=True)))
        if got != n:
            cut = " (the file looks cut short)" if r == len(data_lines) - 1 else ""
            raise LoggerError(f"{where}: line {data_lines[r] + 1}: {got} fields, the header has {n}{cut}")
    try:
        cells = pd.read_csv(io.StringIO(block), sep=delimiter, header=None, names=range(n), na_values=[""],
                            keep_default_na=False, skipinitialspace=True, quotechar='"', decimal="," if comma else ".",
                            engine="c", low_memory=False)
    except pd.errors.ParserError as e:
        raise LoggerError(f"{where}: {' '.join(str(e).split())}") from None

    def numbers(col) -> tuple[np.ndarray, np.ndarray]:
        """The column's numbers (NaN where blank) and where it holds text."""
        if col.dtype.kind in "fiu":
            return col.to_numpy(dtype=float), np.zeros(len(col), bool)
        raw = col.astype(str).str.strip().where(col.notna(), "")
        values = pd.to_numeric(raw.str.replace(",", ".", regex=False) if comma else raw, errors="coerce").to_numpy(dtype=float)
        return values, (raw.to_numpy() != "") & ~np.isfinite(values)

    line_of = lambda r: data_lines[r] + 1  # noqa: E731
    time_col = next((i for i, name in enumerate(names) if re.sub(r"[\s_]", "", name).casefold() in TIME_NAMES), None)
    if time_col is None:
        rate = _sample_rate(metadata)
        if rate is None:
            raise LoggerError(f"{where}: no time column (one named Time, t or Zeit) and no sample rate in the metadata")
        t = np.arange(len(cells)) / rate
    else:
        unit = units[time_col] or "s"
        t, text_cells = numbers(cells[time_col])
        for r in np.flatnonzero(text_cells | ~np.isfinite(t)):
            cell = str(cells[time_col].iloc[r]).strip()
            if _CLOCK.match(cell):
                t[r] = _clock(cell, comma)
            else:
                raise LoggerError(f"{where}: column '{names[time_col]}', line {line_of(r)}: "
                                  f"time is not a number: {cell!r}")
        known = si_of(unit)
        if known is None or known[0] != "s":
            raise LoggerError(f"{where}: column '{names[time_col]}': unit '{unit}' is not a unit of time")
        t = t * known[1]
    check_times(t, where, line_of=line_of)
    channels, skipped = {}, []
    for i, name in enumerate(names):
        if i == time_col:
            continue
        values, text_cells = numbers(cells[i])
        if text_cells.any() and not np.isfinite(values).any():
            skipped.append(name)  # a text column (lap names, markers): not a channel
            continue
        if text_cells.any():
            r = int(np.argmax(text_cells))
            raise LoggerError(f"{where}: channel '{name}', line {line_of(r)}: not a number: {cells[i].iloc[r]!r}")
        channels[name] = channel(name, t, values, units[i], where)
    declared = next((v for k, v in metadata.items() if k.casefold() == "format"), "")
    fmt = FORMATS.get(declared.casefold(), "csv")
    if skipped:
        metadata["skipped text columns"] = ", ".join(skipped)
    return Log(where, fmt, channels, metadata)


def _sample_rate(metadata: dict[str, str]) -> float | None:
    for key, value in metadata.items():
        if key.casefold() in ("sample rate", "samplerate", "sample rate [hz]", "frequency"):
            try:
                rate = float(value.split(",")[0].split()[0])
            except (ValueError, IndexError):
                return None
            return rate if rate > 0 else None
    return None


def _unique(names: list[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for name in names:
        if name in seen:
            seen[name] += 1
            out.append(f"{name} ({seen[name]})")
        else:
            seen[name] = 1
            out.append(name)
    return out
