"""Exceptions for user mistakes. Each message names the file, the key or
channel, and the row where that applies; the CLI prints it as one line."""


class TirelabError(Exception):
    """Base class of every error caused by the user's input."""


class ParameterError(TirelabError):
    """A tire or model parameter that is missing, malformed or unphysical."""


class TelemetryError(TirelabError):
    """A telemetry file or frame that cannot be used as model input."""


class LoggerError(TirelabError):
    """A data-logger file, channel profile or logged channel that cannot be used."""


class FootprintError(TirelabError):
    """A measured contact-patch map that is malformed or inconsistent."""


class SimulationError(TirelabError):
    """A run that cannot go on with the given inputs (e.g. outside a map)."""


class OutputError(TirelabError):
    """Results that cannot be written where they were asked for."""


def one_line(text) -> str:
    """A message on one line: runs of whitespace, newlines included, become one space."""
    return " ".join(str(text).split())


def csv_problem(error: Exception) -> str:
    """What a CSV parser's exception says, in one line: for a ragged row,
    `row 2 (line 4): 3 fields, the header has 2` (rows counted from 0 after the header)."""
    import re

    m = re.search(r"Expected (\d+) fields in line (\d+), saw (\d+)", str(error))
    if m:
        line = int(m.group(2))
        return f"row {line - 2} (line {line}): {m.group(3)} fields, the header has {m.group(1)}"
    return one_line(error)
