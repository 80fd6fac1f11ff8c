"""AiM `.xrk` and `.xrz` files (MyChron, Solo, EVO, MXm ...), read by the
`libxrk` package (MIT; `pip install tirelab[aim]`): each channel at its
own times (libxrk's timecodes, ms), in the unit libxrk reports, converted
to SI; the session's metadata (driver, vehicle, venue, date)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import LoggerError, one_line
from .log import Log, channel


def read(path: str | Path) -> Log:
    path = Path(path)
    where = str(path)
    try:
        import libxrk
    except ImportError:
        raise LoggerError(f"{where}: reading AiM .xrk/.xrz files needs the libxrk package "
                          "(pip install 'tirelab[aim]')") from None
    try:
        xrk = libxrk.aim_xrk(str(path))
    except Exception as e:  # libxrk's own errors on a file it cannot parse
        raise LoggerError(f"{where}: not a readable AiM file (libxrk: {one_line(e) or type(e).__name__})") from None
    channels = {}
    for name, table in xrk.channels.items():
        value_column = next((c for c in table.column_names if c != "timecodes"), None)
        if value_column is None or table.num_rows == 0:
            continue
        t = table.column("timecodes").to_numpy(zero_copy_only=False).astype(float) / 1000.0
        values = table.column(value_column).to_numpy(zero_copy_only=False)
        try:
            values = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            continue  # a text channel: not a signal
        keep = np.concatenate([[True], np.diff(t) > 0])  # a repeated timecode: its first sample
        if np.any(np.diff(t) < 0):
            continue  # a channel whose times go back cannot be a signal; the others still are
        t, values = t[keep], values[keep]
        unit = libxrk.ChannelMetadata.from_channel_table(table).units
        channels[name] = channel(name, t, values, unit, where)
    if not channels:  # libxrk reads a file that is not AiM's as one without channels
        raise LoggerError(f"{where}: no channels: not an AiM .xrk/.xrz file, or an empty one")
    meta = {str(k): str(v) for k, v in (xrk.metadata or {}).items() if v not in (None, "")}
    return Log(where, "aim-xrk", channels, meta)
