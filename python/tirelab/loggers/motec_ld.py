"""MoTeC `.ld` log files, read from the layout the open readers of the
format describe (MoTeC publishes none; docs/physics.md, "Logger files").

Little-endian. The header (at 0): a marker 0x40 (u32), the offsets of the
first channel block (u32 at 8), of the data (12) and of the event block
(36); device serial (u32 at 70), type (8 bytes at 74), version (u16 at 82,
hundredths), channel count (u16 at 86); date (16 bytes at 94), time (126),
driver (64 at 158), vehicle (222), venue (350), session (1508), short
comment (1572). The event block: name, session (64 each), comment (1024).
Channel blocks form a linked list of 124 bytes each: previous and next
block, data offset, sample count (u32 each), an id, the data type (7 float,
0, 3 or 5 integer) and its size in bytes, the sample rate in Hz (u16 each),
shift, multiplier, scale and decimal places (i16 each), name (32 bytes),
short name (8), unit (12). A channel's value is (raw / scale x 10^-dec +
shift) x mul; sample i is at i / rate s.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from ..errors import LoggerError
from .log import Log, channel, read_bytes

MARKER = 0x40
HEADER_SIZE = 1762
CHANNEL = struct.Struct("<IIIIHHHHhhhh32s8s12s40x")
EVENT = struct.Struct("<64s64s1024sH")
#: (type, size in bytes) -> numpy dtype, little-endian.
TYPES = {(7, 2): "<f2", (7, 4): "<f4", (0, 2): "<i2", (0, 4): "<i4", (3, 2): "<i2", (3, 4): "<i4",
         (5, 2): "<i2", (5, 4): "<i4"}
#: More channel blocks than this is a loop or not a channel list.
MAX_CHANNELS = 10_000


def _text(raw: bytes) -> str:
    return raw.split(b"\x00", 1)[0].decode("latin-1").strip()


def read(path: str | Path) -> Log:
    path = Path(path)
    where = str(path)
    data = read_bytes(path)
    if len(data) < HEADER_SIZE:
        raise LoggerError(f"{where}: {len(data)} bytes, shorter than a MoTeC .ld header ({HEADER_SIZE}): "
                          "truncated or not a .ld file")
    marker, = struct.unpack_from("<I", data, 0)
    if marker != MARKER:
        raise LoggerError(f"{where}: not a MoTeC .ld file (marker {marker:#x} at byte 0, expected {MARKER:#x})")
    first, _data_start = struct.unpack_from("<II", data, 8)
    event_at, = struct.unpack_from("<I", data, 36)
    serial, = struct.unpack_from("<I", data, 70)
    version, count = struct.unpack_from("<HH", data, 82)[0], struct.unpack_from("<H", data, 86)[0]
    meta = {
        "Device": _text(data[74:82]), "Device Serial": str(serial), "Device Version": f"{version / 100:.2f}",
        "Log Date": _text(data[94:110]), "Log Time": _text(data[126:142]), "Driver": _text(data[158:222]),
        "Vehicle": _text(data[222:286]), "Venue": _text(data[350:414]), "Session": _text(data[1508:1572]),
        "Comment": _text(data[1572:1636]),
    }
    if event_at and event_at + EVENT.size <= len(data):
        name, session, comment, _venue_at = EVENT.unpack_from(data, event_at)
        meta.update({"Event": _text(name), "Event Session": _text(session), "Long Comment": _text(comment)})
    meta = {k: v for k, v in meta.items() if v}
    channels = {}
    at, seen = first, set()
    while at and len(seen) < min(count or MAX_CHANNELS, MAX_CHANNELS):
        if at in seen:
            raise LoggerError(f"{where}: the channel list loops back to byte {at}: corrupt file")
        seen.add(at)
        if at + CHANNEL.size > len(data):
            raise LoggerError(f"{where}: channel block {len(seen)} at byte {at} runs past the end of the file "
                              f"({len(data)} bytes): truncated")
        (_prev, nxt, start, n, _id, kind, size, rate, shift, mul, scale, dec,
         name, _short, unit) = CHANNEL.unpack_from(data, at)
        name, unit = _text(name), _text(unit)
        label = f"channel '{name}' (block {len(seen)} at byte {at})"
        dtype = TYPES.get((kind, size))
        if dtype is None:
            raise LoggerError(f"{where}: {label}: data type {kind} of {size} bytes is not one of .ld's "
                              "(float 2 or 4 bytes, integer 2 or 4)")
        if rate == 0:
            raise LoggerError(f"{where}: {label}: sample rate 0 Hz")
        if scale == 0:
            raise LoggerError(f"{where}: {label}: scale 0")
        if start + n * size > len(data):
            raise LoggerError(f"{where}: {label}: its {n} samples from byte {start} run past the end of the file "
                              f"({len(data)} bytes): truncated")
        raw = np.frombuffer(data, dtype=dtype, count=n, offset=start).astype(float)
        values = (raw / scale * 10.0 ** (-dec) + shift) * mul
        if not name:
            name = f"channel {len(seen)}"
        while name in channels:
            name += "'"
        channels[name] = channel(name, np.arange(n) / float(rate), values, unit, where)
        at = nxt
    if not channels:
        raise LoggerError(f"{where}: no channels (the header lists {count}, the first block is at byte {first})")
    return Log(where, "motec-ld", channels, meta)
