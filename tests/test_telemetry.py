"""Telemetry in: units, formats, and every bad-input error naming the channel and row."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import tirelab
from tirelab.errors import TelemetryError

HEADER = ["t[s]", "Fz[N]", "Fx[N]", "Fy[N]", "vx[km/h]", "vy[m/s]", "slip_ratio[-]", "slip_angle[deg]",
          "omega[rpm]", "camber[deg]", "T_air[degC]", "T_track[degC]"]


def frame(rows=3, **changes):
    data = {h: np.zeros(rows) for h in HEADER}
    data["t[s]"] = np.arange(rows) * 0.01
    data["Fz[N]"][:] = 1000.0
    data["vx[km/h]"][:] = 72.0
    data["omega[rpm]"][:] = 600.0
    data["camber[deg]"][:] = 30.0
    data["T_air[degC]"][:] = 25.0
    data["T_track[degC]"][:] = 40.0
    for k, v in changes.items():
        data[k] = v
    return pd.DataFrame(data)


def write_csv(tmp_path, df, name="tel.csv"):
    p = tmp_path / name
    df.to_csv(p, index=False)
    return p


def test_csv_units_are_converted_to_si(tmp_path):
    tel = tirelab.Telemetry.read(write_csv(tmp_path, frame()))
    d = tel.data.iloc[0]
    assert d["vx"] == pytest.approx(20.0)
    assert d["omega"] == pytest.approx(600 * 2 * np.pi / 60)
    assert d["camber"] == pytest.approx(np.radians(30))
    assert d["T_air"] == pytest.approx(298.15)
    assert d["T_track"] == pytest.approx(313.15)


def test_parquet_round_trip_keeps_units(tmp_path):
    tel = tirelab.Telemetry.read(write_csv(tmp_path, frame()))
    path = tel.write(tmp_path / "tel.parquet")
    back = tirelab.Telemetry.read(path)
    pd.testing.assert_frame_equal(back.data, tel.data, rtol=1e-12)
    csv = tel.write(tmp_path / "again.csv")
    assert "T_air[degC]" in csv.read_text().splitlines()[0]


def test_parquet_with_units_in_field_metadata(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    df = frame()
    plain = {h.split("[")[0]: df[h].to_numpy() for h in HEADER}
    units = {h.split("[")[0]: h.split("[")[1][:-1] for h in HEADER}
    fields = [pa.field(n, pa.float64(), metadata={"unit": units[n]}) for n in plain]
    table = pa.Table.from_arrays([pa.array(v) for v in plain.values()], schema=pa.schema(fields))
    pq.write_table(table, tmp_path / "meta.parquet")
    tel = tirelab.Telemetry.read(tmp_path / "meta.parquet")
    assert tel.data["vx"].iloc[0] == pytest.approx(20.0)


def test_from_dataframe_with_a_units_mapping():
    df = frame().rename(columns=lambda h: h.split("[")[0])
    units = {h.split("[")[0]: h.split("[")[1][:-1] for h in HEADER}
    tel = tirelab.Telemetry.from_dataframe(df, units=units)
    assert tel.data["omega"].iloc[0] == pytest.approx(62.83185, rel=1e-6)


@pytest.mark.parametrize("mutate, message", [
    (lambda df: df.drop(columns=["Fy[N]"]), "missing channel(s) Fy"),
    (lambda df: df.rename(columns={"vx[km/h]": "vx"}), "channel 'vx' has no unit"),
    (lambda df: df.rename(columns={"vx[km/h]": "vx[bananas]"}), "channel 'vx': unknown unit 'bananas'"),
    (lambda df: df.rename(columns={"vx[km/h]": "vx[N]"}), "channel 'vx': unit 'N' is not a unit of"),
    (lambda df: df.assign(**{"Fz[N]": [1000.0, np.nan, 1000.0]}), "channel 'Fz', row 1 (line 3): not a number"),
    (lambda df: df.assign(**{"t[s]": [0.0, 0.02, 0.01]}), "channel 't', row 2 (line 4): time does not increase"),
    (lambda df: df.assign(**{"camber[deg]": [0.0, 85.0, 0.0]}), "channel 'camber', row 1 (line 3): 85 deg is outside"),
    (lambda df: df.assign(**{"T_track[degC]": [40.0, 40.0, 150.0]}), "channel 'T_track', row 2 (line 4)"),
    (lambda df: df.iloc[:1], "needs at least two rows"),
])
def test_bad_telemetry_is_named(tmp_path, mutate, message):
    path = write_csv(tmp_path, mutate(frame()))
    with pytest.raises(TelemetryError) as e:
        tirelab.Telemetry.read(path)
    assert str(path) in str(e.value)
    assert message in str(e.value)


def test_unknown_format_and_missing_file(tmp_path):
    (tmp_path / "x.txt").write_text("hello")
    with pytest.raises(TelemetryError, match="unknown telemetry format"):
        tirelab.Telemetry.read(tmp_path / "x.txt")
    with pytest.raises(TelemetryError, match="no such file"):
        tirelab.Telemetry.read(tmp_path / "none.csv")


def test_wheel_in_the_air_is_a_normal_input(tmp_path):
    tel = tirelab.Telemetry.read(write_csv(tmp_path, frame(**{"Fz[N]": [1000.0, 0.0, -50.0]})))
    res = tirelab.simulate_thermal("rear_180_55_ZR17", tel, dt=0.005)
    assert np.isfinite(res.channels.to_numpy()).all()
