"""Logger files in: the readers against files of known content (written here,
independently, from each format's description), the channel profiles, gaps,
the sign check, and the command line."""

import math
import re
import struct
import subprocess
import sys

import numpy as np
import pytest

from tirelab import loggers
from tirelab.errors import LoggerError

G0 = 9.80665


# -- a MoTeC .ld writer, from the layout the open readers describe (not the reader's code) --------
def write_ld(path, channels, *, driver="A. Rider", vehicle="Pre-Moto3", venue="Test Circuit", event="Test day",
             cut=None, marker=0x40, loop=False, count=None):
    """channels: (name, unit, rate Hz, raw array, (type, size), shift, mul, scale, dec)."""
    header = bytearray(1762)
    struct.pack_into("<I", header, 0, marker)
    event_at = 1762
    event_block = bytearray(1154)
    event_block[0:len(event)] = event.encode()
    first_meta = event_at + len(event_block)
    meta_size = 124
    data_at = first_meta + meta_size * len(channels)
    struct.pack_into("<III", header, 8, first_meta, data_at, 0)
    struct.pack_into("<I", header, 36, event_at)
    struct.pack_into("<I", header, 70, 8004)
    header[74:77] = b"ADL"
    struct.pack_into("<HH", header, 82, 420, 0xADB0)
    struct.pack_into("<I", header, 86, len(channels) if count is None else count)
    header[94:104] = b"17/12/2026"
    header[126:134] = b"14:05:09"
    for off, text in ((158, driver), (222, vehicle), (350, venue)):
        header[off:off + len(text)] = text.encode()
    metas, blobs, at = [], [], data_at
    for i, (name, unit, rate, raw, (kind, size), shift, mul, scale, dec) in enumerate(channels):
        dtype = {(7, 2): "<f2", (7, 4): "<f4", (3, 2): "<i2", (5, 4): "<i4", (0, 2): "<i2"}[(kind, size)]
        blob = np.asarray(raw).astype(dtype).tobytes()
        prev = first_meta + meta_size * (i - 1) if i else 0
        nxt = first_meta + meta_size * (i + 1) if i + 1 < len(channels) else (first_meta if loop else 0)
        block = bytearray(meta_size)
        struct.pack_into("<IIIIHHHHhhhh", block, 0, prev, nxt, at, len(raw), 0x2EE1 + i, kind, size, rate,
                         shift, mul, scale, dec)
        block[32:32 + len(name)] = name.encode()
        block[64:64 + min(len(name), 8)] = name[:8].encode()
        block[72:72 + len(unit)] = unit.encode("latin-1")
        metas.append(bytes(block))
        blobs.append(blob)
        at += len(blob)
    data = bytes(header) + bytes(event_block) + b"".join(metas) + b"".join(blobs)
    path.write_bytes(data[:cut] if cut else data)
    return path


def test_a_motec_ld_file_reads_back_every_channel_unit_rate_and_value(tmp_path):
    rng = np.random.default_rng(1)
    speed = rng.integers(0, 3000, 200)          # 0.1 km/h steps, int16
    lean = rng.normal(0, 20, 100)               # deg, float32 at 50 Hz
    g = rng.integers(-20000, 20000, 400)        # int32, scale 1000 (0.001 g), 200 Hz
    temp = rng.normal(60, 5, 10).astype(np.float16)
    path = write_ld(tmp_path / "a.ld", [
        ("Ground Speed", "km/h", 100, speed, (3, 2), 0, 1, 1, 1),
        ("Lean Angle", "deg", 50, lean, (7, 4), 0, 1, 1, 0),
        ("G Force Lat", "G", 200, g, (5, 4), 0, 1, 1000, 0),
        ("Tyre Temp", "C", 5, temp, (7, 2), 10, 2, 1, 0),
    ])
    log = loggers.read(path)
    assert log.format == "motec-ld" and log.names == ["Ground Speed", "Lean Angle", "G Force Lat", "Tyre Temp"]
    assert log.metadata["Driver"] == "A. Rider" and log.metadata["Venue"] == "Test Circuit"
    assert log.metadata["Device"] == "ADL" and log.metadata["Device Version"] == "4.20"
    assert log.metadata["Event"] == "Test day" and log.metadata["Log Date"] == "17/12/2026"
    s, le, gl, tt = (log[n] for n in log.names)
    assert [c.rate for c in (s, le, gl, tt)] == pytest.approx([100, 50, 200, 5])
    assert s.unit == "m/s" and np.allclose(s.values, speed * 0.1 / 3.6, rtol=1e-12)   # dec 1: raw x 10^-1 km/h
    assert le.unit == "rad" and np.allclose(le.values, np.radians(lean.astype(np.float32).astype(float)), rtol=1e-12)
    assert gl.unit == "m/s^2" and np.allclose(gl.values, g / 1000 * G0, rtol=1e-12)
    # (raw / scale 10^-dec + shift) mul, in degC, then K
    assert tt.unit == "K" and np.allclose(tt.values, (temp.astype(float) + 10) * 2 + 273.15, rtol=1e-12)
    assert s.t[-1] == pytest.approx(1.99) and gl.t[1] == pytest.approx(0.005)


@pytest.mark.parametrize("kw, message", [
    ({"cut": 1000}, "shorter than a MoTeC .ld header"),
    ({"cut": 3100}, "run past the end of the file (3100 bytes): truncated"),
    ({"marker": 0x41}, "not a MoTeC .ld file"),
    ({"loop": True, "count": 5}, "the channel list loops back to byte 2916"),
])
def test_a_truncated_or_corrupt_ld_file_is_one_line_naming_the_file(tmp_path, kw, message):
    path = write_ld(tmp_path / "bad.ld", [("Speed", "km/h", 10, np.arange(100), (3, 2), 0, 1, 1, 0),
                                          ("Lean", "deg", 10, np.arange(100), (3, 2), 0, 1, 1, 0)], **kw)
    with pytest.raises(LoggerError, match=re.escape(message)) as e:
        loggers.read(path)
    assert str(path) in str(e.value) and "\n" not in str(e.value)


# -- CSV exports ------------------------------------------------------------------------------------
def _aim(t, columns, units, *, extra_meta=True, sep=",", newline="\r\n"):
    meta = ['"Format","AiM CSV File"', '"Session","Fuji GP Sh"', '"Vehicle","SFJ"', '"Racer","CMD"',
            '"Date","Tuesday, December 16, 2025"', '"Time","11:49 AM"', '"Sample Rate","20"',
            f'"Duration","{t[-1]:g}"', '"Segment","Session"']
    if extra_meta:
        meta += ['"Beacon Markers","145.982","266.988","1135"', '"Segment Times","2:25.982","2:01.006"']
    rows = meta + ["", sep.join(f'"{c}"' for c in ["Time", *columns]), sep.join(f'"{u}"' for u in ["s", *units]), ""]
    return rows


def test_an_aim_race_studio_export_reads_with_its_metadata_units_and_rate(tmp_path):
    t = np.arange(0, 10, 0.05)
    speed, lat, gyro, wt = 100 + 10 * np.sin(t), 0.5 * np.sin(t), 20 * np.sin(t), np.full(len(t), 80.0)
    rows = _aim(t, ["GPS Speed", "GPS Nsat", "GPS LatAcc", "GPS Gyro", "WT"], ["km/h", " ", "g", "deg/s", "°C"])
    rows += [",".join(f'"{v:.3f}"' for v in r) for r in zip(t, speed, np.full(len(t), 9), lat, gyro, wt)]
    path = tmp_path / "aim.csv"
    path.write_bytes(("\r\n".join(rows) + "\r\n").encode("cp1252"))
    log = loggers.read(path)
    assert log.format == "aim-csv" and log.names == ["GPS Speed", "GPS Nsat", "GPS LatAcc", "GPS Gyro", "WT"]
    assert log.metadata["Session"] == "Fuji GP Sh" and log.metadata["Sample Rate"] == "20"
    assert log.metadata["Date"] == "Tuesday, December 16, 2025"
    assert log["GPS Speed"].rate == pytest.approx(20)
    assert np.allclose(log["GPS Speed"].values, np.round(speed, 3) / 3.6)
    assert np.allclose(log["GPS LatAcc"].values, np.round(lat, 3) * G0)
    assert np.allclose(log["GPS Gyro"].values, np.radians(np.round(gyro, 3)))
    assert log["WT"].unit == "K" and np.allclose(log["WT"].values, 353.15)
    assert log["GPS Nsat"].unit == "1"


def test_a_motec_i2_export_with_two_metadata_columns_and_blank_rows_reads(tmp_path):
    t = np.arange(0, 5, 0.1)
    head = ['"Format","MoTeC CSV File",,,"Workbook","Bike"', '"Venue","Mugello",,,"Worksheet","Lap"',
            '"Vehicle","Pre-Moto3",,,"Vehicle Desc",""', '"Driver","A. Rider",,,"Engine ID",""',
            '"Device","ADL"', '"Comment","",,,"Session","FP1"', '"Log Date","17/12/2026",,,"Origin Time","0.000","s"',
            '"Log Time","14:05:09",,,"Start Time","0.000","s"', '"Sample Rate","10.000","Hz",,"End Time","4.900","s"',
            '"Duration","4.900","s",,"Start Distance","0","m"', '"Range","entire outing",,,"End Distance","123","m"',
            '"Beacon Markers","1.000 2.500 "', "", "",
            '"Time","Ground Speed","G Force Lat","Lean Angle","Gear"', '"s","km/h","G","deg",""', "", ""]
    body = [",".join(f'"{v:.3f}"' for v in (ti, 90 + ti, 0.1 * ti, -5 * ti, 3)) for ti in t]
    path = tmp_path / "motec.csv"
    path.write_text("\r\n".join(head + body) + "\r\n")
    log = loggers.read(path)
    assert log.format == "motec-csv" and log.metadata["Venue"] == "Mugello"
    assert log.metadata["Sample Rate"] == "10.000 Hz" and log.metadata["End Time"] == "4.900 s"
    assert log.names == ["Ground Speed", "G Force Lat", "Lean Angle", "Gear"]
    assert np.allclose(log["Ground Speed"].values, (90 + t) / 3.6)
    assert np.allclose(log["G Force Lat"].values, 0.1 * t * G0, atol=1e-9)
    assert log["Lean Angle"].unit == "rad" and log["Gear"].unit == "1"


def test_a_2d_style_export_with_semicolons_decimal_commas_and_units_in_the_header_reads(tmp_path):
    t = np.arange(0, 3, 0.01)
    head = ["2D Analyzer export", "Datei: run_07", "", "Zeit [s];Speed [km/h];Schräglage [°];Lufttemperatur [°C]"]
    body = [";".join(f"{v:.3f}".replace(".", ",") for v in (ti, 50 + ti, 10 * ti, 21.5)) for ti in t]
    path = tmp_path / "2d.txt"
    path.write_bytes(("\n".join(head + body) + "\n").encode("cp1252"))
    log = loggers.read(path)
    assert log.names == ["Speed", "Schräglage", "Lufttemperatur"]
    assert log["Speed"].rate == pytest.approx(100)
    assert np.allclose(log["Speed"].values, (50 + t) / 3.6) and np.allclose(log["Schräglage"].values, np.radians(10 * t))
    assert np.allclose(log["Lufttemperatur"].values, 294.65)
    mapped = loggers.map_channels(log, "2d")
    assert set(mapped.values) == {"speed", "lean", "T_air"}


def test_a_utf16_export_with_a_bom_reads(tmp_path):
    text = "Time\tSpeed\tLean\ns\tkm/h\tdeg\n" + "".join(f"{i / 10}\t{50 + i}\t{i}\n" for i in range(30))
    path = tmp_path / "u16.csv"
    path.write_bytes(text.encode("utf-16"))
    log = loggers.read(path)
    assert log.names == ["Speed", "Lean"] and np.allclose(log["Speed"].values[:3], np.array([50, 51, 52]) / 3.6)


@pytest.mark.parametrize("body, message", [
    ("Time,Speed\ns,km/h\n0,1\n0.1,2\n0.05,3\n0.2,4\n", "time goes backwards at row 2 (line 5) (0.1 s, then 0.05 s)"),
    ("Time,Speed\ns,km/h\n0,1\n0.1,fast\n0.2,4\n0.3,4\n", "channel 'Speed', line 4: not a number: 'fast'"),
    ("Time,Speed,Lean\ns,km/h,deg\n0,1,2\n0.1,2,3\n0.2,4", "line 5: 2 fields, the header has 3 (the file looks cut short)"),
    ("0,1\n0.1,2\n", "no header row above the numbers"),
    ("", "the file is empty"),
    ("Time,Speed\nkg,km/h\n0,1\n0.1,2\n", "column 'Time': unit 'kg' is not a unit of time"),
])
def test_bad_csv_exports_are_one_line_naming_file_channel_and_line(tmp_path, body, message):
    path = tmp_path / "bad.csv"
    path.write_text(body)
    with pytest.raises(LoggerError, match=re.escape(message)) as e:
        loggers.read(path)
    assert str(path) in str(e.value) and "\n" not in str(e.value)


# -- profiles, gaps and signs ------------------------------------------------------------------------
def _cornering_log(tmp_path, *, flip_lat=False, gap=None, blank=None, lat=True, yaw=True, name="log.csv"):
    """An AiM export of a bike weaving at 25 m/s: lean +-40 deg (positive right), in AiM's signs
    (lateral acceleration and yaw rate positive turning right)."""
    t = np.arange(0, 40, 0.05)
    v = 25 + 2 * np.sin(t / 4)
    lean = np.radians(40) * np.sin(2 * np.pi * t / 8)
    a_right = G0 * np.tan(lean) * 0.9
    cols, units, data = ["GPS Speed", "Lean Angle"], ["km/h", "deg"], [v * 3.6, np.degrees(lean)]
    if lat:
        cols.append("GPS LatAcc"), units.append("g"), data.append((-1 if flip_lat else 1) * a_right / G0)
    if yaw:
        cols.append("GPS Gyro"), units.append("deg/s"), data.append(np.degrees(a_right / v))
    rows = _aim(t, cols, units)
    for i, ti in enumerate(t):
        if gap is not None and gap[0] <= ti < gap[1]:
            continue
        cells = [f'"{ti:.3f}"'] + [f'"{d[i]:.3f}"' for d in data]
        if blank is not None and blank[0] <= ti < blank[1]:
            cells[1] = '""'
        rows.append(",".join(cells))
    path = tmp_path / name
    path.write_text("\n".join(rows) + "\n")
    return path


def test_the_profile_says_what_it_found_and_what_is_missing(tmp_path):
    log = loggers.read(_cornering_log(tmp_path))
    match = loggers.Profile.load("aim").match(log)
    assert match.found == {"speed": "GPS Speed", "lean": "Lean Angle", "lateral_acceleration": "GPS LatAcc",
                           "yaw_rate": "GPS Gyro"}
    lines = match.describe()
    assert "lateral_acceleration       <- 'GPS LatAcc' [g], 20 Hz, sign flipped" in lines
    assert any(line.startswith("T_track") and "missing (looked for 'Track Temp'" in line for line in lines)
    mapped = match.series()
    # in tirelab's signs a right lean turns right: lateral acceleration and yaw rate negative
    right = mapped["lean"] > 0.3
    assert np.all(mapped["lateral_acceleration"][right] < 0) and np.all(mapped["yaw_rate"][right] < 0)


def test_matching_ignores_case_spaces_and_underscores(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("extends: aim\nchannels:\n  lean: {names: [LEAN_angle_deg]}\n")
    log = loggers.read(_cornering_log(tmp_path))
    log.channels["lean angle deg"] = log.channels.pop("Lean Angle")
    log.channels["lean angle deg"].name = "lean angle deg"
    assert loggers.Profile.load(path).match(log).found["lean"] == "lean angle deg"


def test_a_flipped_lateral_acceleration_is_named(tmp_path):
    log = loggers.read(_cornering_log(tmp_path, flip_lat=True))
    with pytest.raises(LoggerError, match=re.escape("channel 'GPS LatAcc' (lateral_acceleration) looks flipped")) as e:
        loggers.map_channels(log, "aim")
    assert "sign: -1 under channels.lateral_acceleration" in str(e.value)


def test_two_disagreeing_channels_are_named_both(tmp_path):
    log = loggers.read(_cornering_log(tmp_path, flip_lat=True, yaw=False))
    with pytest.raises(LoggerError, match="'Lean Angle' \\(lean\\) and 'GPS LatAcc' \\(lateral_acceleration\\) "
                                          "disagree in sign on 100 % of"):
        loggers.map_channels(log, "aim")


def test_short_gaps_are_filled_and_reported_long_ones_refused_with_their_time(tmp_path):
    log = loggers.read(_cornering_log(tmp_path, gap=(10.0, 10.3), blank=(20.0, 20.2)))
    mapped = loggers.map_channels(log, "aim")
    assert mapped.gap_report() == ["9.95 to 10.30 s (0.35 s): 'GPS Speed', 'Lean Angle', 'GPS LatAcc', 'GPS Gyro'",
                                   "19.95 to 20.20 s (0.25 s): 'GPS Speed'"]
    assert np.all(np.isfinite(mapped["speed"])) and np.diff(mapped.t) == pytest.approx(0.05)
    long = loggers.read(_cornering_log(tmp_path, gap=(10.0, 11.2), name="long.csv"))
    with pytest.raises(LoggerError, match=re.escape("channel 'GPS Speed' (speed) from 9.95 to 11.20 s (1.25 s): "
                                                    "longer than the 0.5 s")):
        loggers.map_channels(long, "aim")
    assert loggers.map_channels(long, "aim", max_gap=1.5).gaps


def test_a_profile_that_maps_nothing_or_misses_the_speed_is_refused(tmp_path):
    log = loggers.read(_cornering_log(tmp_path))
    lean_only = tmp_path / "lean.yaml"
    lean_only.write_text("name: lean only\nchannels:\n  speed: [Velocity]\n  lean: [Lean Angle]\n")
    with pytest.raises(LoggerError, match="profile 'lean only' finds no speed channel \\(looked for speed: 'Velocity'; "
                                          "the file has 'GPS Speed', 'Lean Angle'"):
        loggers.tire_inputs(log, lean_only)
    path = tmp_path / "none.yaml"
    path.write_text("name: none\nchannels:\n  speed: [Velocity]\n")
    with pytest.raises(LoggerError, match="profile 'none' maps no channel of the file \\(the file has 'GPS Speed'"):
        loggers.map_channels(log, path)


@pytest.mark.parametrize("text, message", [
    ("channels:\n  sped: [Speed]\n", "channels.sped: unknown role"),
    ("channels:\n  speed: {names: [Speed], sign: 2}\n", "channels.speed.sign: 2: 1"),
    ("channels:\n  speed: {names: [Speed], unit: deg}\n", "channels.speed.unit: 'deg' is not a unit of m/s"),
    ("chanels:\n  speed: [Speed]\n", "unknown key 'chanels'"),
    ("channels:\n  speed: {name: Speed}\n", "channels.speed: give 'names'"),
])
def test_bad_profiles_name_the_key(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(LoggerError, match=re.escape(message)) as e:
        loggers.Profile.load(path)
    assert str(path) in str(e.value)


def test_every_shipped_profile_loads_with_known_roles():
    assert loggers.shipped_profiles() == ["2d", "aim", "motec", "tirelab"]
    for name in loggers.shipped_profiles():
        p = loggers.Profile.load(name)
        assert set(p.roles) <= set(loggers.ROLES) and "speed" in p.roles and "lean" in p.roles


def test_a_stop_in_the_log_is_refused_with_its_time(tmp_path):
    t = np.arange(0, 5, 0.1)
    body = "Time,Speed,Lean\ns,km/h,deg\n" + "".join(f"{ti:.1f},{0 if 2 <= ti < 3 else 40},{5}\n" for ti in t)
    path = tmp_path / "stop.csv"
    path.write_text(body)
    with pytest.raises(LoggerError, match="below 1 m/s from 2.00 to 2.90 s"):
        loggers.tire_inputs(path, _tirelab_profile(tmp_path))
    assert loggers.tire_inputs(path, _tirelab_profile(tmp_path), end=1.9)["rear"].duration == pytest.approx(1.9)


def _tirelab_profile(tmp_path):
    p = tmp_path / "plain.yaml"
    p.write_text("channels:\n  speed: [Speed]\n  lean: [Lean]\n")
    return p


def test_the_estimate_leans_the_tires_with_the_bike_and_loads_them_with_its_weight(tmp_path):
    inputs = loggers.tire_inputs(_cornering_log(tmp_path), "aim", bike="pre_moto3")
    from tirelab.vehicle import Bike

    bike = Bike.load("pre_moto3")
    front, rear = inputs["front"].data, inputs["rear"].data
    lean = loggers.map_channels(loggers.read(tmp_path / "log.csv"), "aim")["lean"]
    assert np.allclose(rear["camber"], lean) and np.allclose(front["camber"], lean)  # ISO: leaning right, camber > 0
    assert np.allclose(front["Fz"] + rear["Fz"], bike.mass * 9.81, rtol=1e-9)  # no aero lift
    # Fy = Fz a_y / g on each tire, a_y the lean's with the crown's offset: below g tan(lean)
    ay = rear["Fy"] / rear["Fz"] * 9.81
    right = lean > 0.5
    assert np.all(ay[right] < 0) and np.all(np.abs(ay[right]) < 9.81 * np.tan(lean[right]))


def test_import_writes_both_tires_inputs_and_results(tmp_path):
    log = _cornering_log(tmp_path)
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", "import", str(log), "--profile", "aim", "--bike",
                        "pre_moto3", "--out", str(out), "--no-figures", "--end", "20 s"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "speed                      <- 'GPS Speed' [km/h], 20 Hz" in r.stdout
    for name in ("front_inputs.csv", "rear_inputs.csv", "front/channels.csv", "rear/channels.csv"):
        assert (out / name).is_file(), name
    bad = _cornering_log(tmp_path, flip_lat=True, name="flipped.csv")
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", "import", str(bad), "--profile", "aim", "--out",
                        str(tmp_path / "nothing")], capture_output=True, text=True)
    assert r.returncode == 2 and "looks flipped" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "nothing").exists()


# -- AiM .xrk / .xrz through libxrk -------------------------------------------------------------------
def test_an_xrk_file_becomes_a_log_through_libxrks_channel_tables(tmp_path, monkeypatch):
    """libxrk parses the binary (no .xrk can be shipped or written here: the
    format is AiM's, undescribed, and libxrk has no writer); what tirelab
    does with libxrk's result is checked on a `LogFile` of libxrk's own
    types: channel tables of timecodes (ms) and values, units in the field
    metadata (`ChannelMetadata`), each channel at its own rate."""
    libxrk = pytest.importorskip("libxrk")
    import pyarrow as pa

    def table(name, ms, values, units):
        field = pa.field(name, pa.float32()).with_metadata(libxrk.ChannelMetadata(units=units).to_field_metadata())
        return pa.table({"timecodes": pa.array(ms, pa.int64()), name: pa.array(values, pa.float32())},
                        schema=pa.schema([pa.field("timecodes", pa.int64()), field]))

    ms20, ms100 = np.arange(0, 10_000, 50), np.arange(0, 10_000, 10)
    fake = libxrk.LogFile(channels={"GPS Speed": table("GPS Speed", ms20, 20 + ms20 / 1000, "m/s"),
                                    "LateralAcc": table("LateralAcc", ms100, np.sin(ms100 / 1000), "G"),
                                    "WT": table("WT", ms20, np.full(len(ms20), 80.0), "C")},
                          laps=pa.table({"num": [1]}), metadata={"Driver": "CMD", "Venue": "Fuji", "Log Date": ""},
                          file_name="x.xrk")
    path = tmp_path / "session.xrk"
    path.write_bytes(b"stand-in")
    monkeypatch.setattr(libxrk, "aim_xrk", lambda p: fake)
    log = loggers.read(path)
    assert log.format == "aim-xrk" and log.names == ["GPS Speed", "LateralAcc", "WT"]
    assert log.metadata == {"Driver": "CMD", "Venue": "Fuji"}
    assert log["GPS Speed"].rate == pytest.approx(20) and log["LateralAcc"].rate == pytest.approx(100)
    assert np.allclose(log["GPS Speed"].values, (20 + ms20 / 1000).astype(np.float32))
    assert np.allclose(log["LateralAcc"].values, np.sin(ms100 / 1000).astype(np.float32) * G0)
    assert log["WT"].unit == "K" and np.allclose(log["WT"].values, 353.15)
    assert log["LateralAcc"].t[1] == pytest.approx(0.01)


def test_a_corrupt_xrk_file_is_one_line(tmp_path):
    pytest.importorskip("libxrk")
    path = tmp_path / "bad.xrk"
    path.write_bytes(bytes(range(256)) * 8)
    with pytest.raises(LoggerError, match="no channels: not an AiM .xrk/.xrz file, or an empty one") as e:
        loggers.read(path)
    assert str(path) in str(e.value) and "\n" not in str(e.value)


def test_the_frame_puts_every_channel_on_one_time_base_with_its_units(tmp_path):
    path = write_ld(tmp_path / "f.ld", [("Speed", "km/h", 10, np.arange(20) * 10, (3, 2), 0, 1, 1, 0),
                                        ("Lean", "deg", 20, np.arange(40), (3, 2), 0, 1, 1, 0)])
    frame = loggers.read(path).frame()
    assert list(frame.columns) == ["Speed", "Lean"] and frame.attrs["units"] == {"Speed": "m/s", "Lean": "rad"}
    assert np.diff(frame.index).min() == pytest.approx(0.05)
    assert frame["Speed"].iloc[1] == pytest.approx(5 / 3.6)  # halfway between 0 and 10 km/h
    assert np.isnan(frame["Speed"].iloc[-1])  # Speed ends at 1.9 s, Lean at 1.95 s


@pytest.mark.parametrize("command", [["thermal"], ["mechanics", "run", "--coupled"]])
def test_thermal_and_mechanics_run_take_a_logger_file_with_a_profile(tmp_path, command):
    log = _cornering_log(tmp_path)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", *command, str(log), "--profile", "aim", "--tire",
                        "rear_115_75_R17", "--bike", "pre_moto3_moto3_tires", "--out", str(out), "--no-figures"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (out / "channels.csv").is_file() and "rear_115_75_R17" in r.stdout
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", *command, str(log), "--tire", "rear_115_75_R17",
                        "--out", str(tmp_path / "plain")], capture_output=True, text=True)
    assert r.returncode == 2 and "(a logger file? map its channels with --profile" in r.stderr


def _gps_log(tmp_path, *, flip_lat=False, name="gps.csv"):
    """Speed, a ground-plane lateral acceleration (AiM's signs) and the GPS
    track of a bike weaving along y = 8 sin(x / 20) at 20 m/s, no lean channel."""
    earth, lat0 = 6371008.8, np.radians(45.0)
    s = np.arange(0, 800, 1.0)  # 20 Hz at 20 m/s
    x, y = s, 8 * np.sin(s / 20)
    k = -(8 / 400) * np.sin(s / 20) / (1 + (0.4 * np.cos(s / 20)) ** 2) ** 1.5  # curvature, positive left
    a_left = 400 * k
    lat, lon = np.degrees(lat0 + y / earth), np.degrees(x / (earth * np.cos(lat0)))
    rows = _aim(s / 20, ["GPS Speed", "GPS LatAcc", "GPS Latitude", "GPS Longitude"], ["km/h", "g", "deg", "deg"])
    sign = 1 if flip_lat else -1  # AiM: positive turning right
    rows += [f'"{t:.3f}","72.00","{sign * a / G0:.4f}","{la:.9f}","{lo:.9f}"'
             for t, a, la, lo in zip(s / 20, a_left, lat, lon)]
    path = tmp_path / name
    path.write_text("\n".join(rows) + "\n")
    return path


def test_the_gps_track_checks_a_lone_lateral_channel(tmp_path):
    mapped = loggers.map_channels(loggers.read(_gps_log(tmp_path)), "aim")
    assert mapped.signs == "signs agree: lateral_acceleration, GPS track"
    with pytest.raises(LoggerError, match=re.escape("channel 'GPS LatAcc' (lateral_acceleration) looks flipped")):
        loggers.map_channels(loggers.read(_gps_log(tmp_path, flip_lat=True, name="f.csv")), "aim")
    lone = tmp_path / "lone.csv"
    lone.write_text("Time,Speed,Lean\ns,km/h,deg\n" + "".join(f"{i / 10},{60},{10}\n" for i in range(100)))
    assert loggers.map_channels(loggers.read(lone), _tirelab_profile(tmp_path)).signs.startswith(
        "signs not checked: lean alone")


def test_without_a_lean_the_replay_leans_for_the_logged_acceleration_on_the_bikes_crown(tmp_path):
    from tirelab.loggers import estimate
    from tirelab.vehicle import Bike
    from tirelab.vehicle.maneuvers import crown_and_height, lean_acceleration

    bike = Bike.load("pre_moto3_moto3_tires")
    mapped = loggers.map_channels(loggers.read(_gps_log(tmp_path)), "aim")
    lean = estimate.trace(mapped, bike)["lean"].to_numpy()
    # what replay(bike=) turns the lean back into: the logged acceleration
    assert np.allclose(lean_acceleration(lean, *crown_and_height(bike)), mapped["lateral_acceleration"], atol=1e-12)
    assert np.max(np.abs(lean)) > np.max(np.abs(np.arctan(mapped["lateral_acceleration"] / 9.81)))  # the crown asks more


def test_forces_beyond_the_tires_grip_are_said(tmp_path):
    t = np.arange(0, 10, 0.05)
    body = "Time,Speed,Lean\ns,km/h,deg\n" + "".join(f"{ti:.2f},{150},{62 * np.sin(ti):.2f}\n" for ti in t)
    path = tmp_path / "hard.csv"
    path.write_text(body)
    inputs = loggers.tire_inputs(path, _tirelab_profile(tmp_path), bike="pre_moto3")
    notes = inputs["front"].notes + inputs["rear"].notes
    assert notes and "need more grip than" in notes[0] and "held at its peak" in notes[0]


def test_profile_cycles_signs_and_ambiguous_names_are_refused(tmp_path):
    loop = tmp_path / "loop.yaml"
    loop.write_text("extends: loop.yaml\nchannels:\n  speed: [Speed]\n")
    with pytest.raises(LoggerError, match="extends itself"):
        loggers.Profile.load(loop)
    flag = tmp_path / "flag.yaml"
    flag.write_text("channels:\n  speed: {names: [Speed], sign: true}\n")
    with pytest.raises(LoggerError, match="channels.speed.sign: True: 1"):
        loggers.Profile.load(flag)
    twin = tmp_path / "twin.csv"
    twin.write_text("Time,lean angle,LEAN_ANGLE,Speed\ns,deg,deg,km/h\n0,1,2,50\n0.1,1,2,50\n0.2,1,2,50\n")
    with pytest.raises(LoggerError, match="'Lean Angle' matches channels 'lean angle', 'LEAN_ANGLE'"):
        loggers.map_channels(loggers.read(twin), "aim")


def test_a_front_tire_gets_the_front_wheels_inputs_and_the_log_options_work(tmp_path):
    log = _cornering_log(tmp_path)
    run = [sys.executable, "-m", "tirelab.cli", "thermal", str(log), "--profile", "aim", "--tire", "front_120_70_ZR17",
           "--no-figures"]
    r = subprocess.run([*run, "--out", str(tmp_path / "f"), "--start", "5 s", "--end", "25 s", "--t-track", "50 degC"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    import pandas as pd

    channels = pd.read_csv(tmp_path / "f" / "channels.csv")
    assert channels.iloc[-1, 0] == pytest.approx(20.0, abs=0.06)  # 5 to 25 s
    r = subprocess.run([*run, "--out", str(tmp_path / "g"), "--wheel", "rear"], capture_output=True, text=True)
    assert r.returncode == 2 and "front_120_70_ZR17 is a front tire" in r.stderr


def test_fmu_export_to_a_folder_is_one_line(tmp_path):
    pytest.importorskip("fmpy")
    folder = tmp_path / "x.fmu"
    folder.mkdir()
    r = subprocess.run([sys.executable, "-m", "tirelab.cli", "fmu", "export", str(folder), "--tire", "rear_180_55_ZR17"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "a folder, not a file" in r.stderr and len(r.stderr.strip().splitlines()) == 1
