"""Measured contact-patch maps: checks on load, interpolation, range errors
and clamping, and agreement with the toroidal patch they were sampled from."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

import tirelab
from tirelab.errors import FootprintError, SimulationError
from helpers import constant_telemetry


def toroidal_footprints(tire, fz, p_bar, camber_deg):
    """Footprints from the toroidal formula (what a measured map would hold)."""
    g = tire.spec.geometry
    cp = tire.spec.contact_patch
    rows = []
    for f in fz:
        for p in p_bar:
            for c in camber_deg:
                d = f / (cp.stiffness_at_zero_pressure + cp.stiffness_per_bar * p)
                gam = np.radians(c)
                rho = (g.unloaded_radius - g.crown_radius + g.crown_radius * np.cos(gam)) / np.cos(gam)
                length, width = 2 * np.sqrt(2 * rho * d), 2 * np.sqrt(2 * g.crown_radius * d)
                rows.append([f, p, c, length * 1e3, width * 1e3, np.pi / 4 * length * width * 1e4, -g.crown_radius * gam * 1e3])
    return pd.DataFrame(rows, columns=["Fz[N]", "p[bar]", "camber[deg]", "length[mm]", "width[mm]", "area[cm^2]",
                                       "y_centre[mm]"])


def map_tire(tmp_path, df, clamp=False):
    df.to_csv(tmp_path / "fp.csv", index=False)
    (tmp_path / "t.yaml").write_text(yaml.safe_dump({
        "base": "rear_180_55_ZR17",
        "contact_patch": {"source": "test map", "model": "map", "file": "fp.csv", "clamp": clamp,
                          "stiffness_at_zero_pressure": None, "stiffness_per_bar": None}}))
    return tirelab.Tire.load(tmp_path / "t.yaml")


def test_map_reproduces_the_patch_it_samples(tmp_path, record):
    rear = tirelab.Tire.load("rear_180_55_ZR17")
    df = toroidal_footprints(rear, np.linspace(400, 2400, 41), [1.6, 1.9, 2.2, 2.5], np.linspace(0, 60, 61))
    tire = map_tire(tmp_path, df)
    tel = tirelab.maneuvers.slalom(duration=10.0)["rear"]
    a = tirelab.simulate_thermal(rear, tel).channels
    b = tirelab.simulate_thermal(tire, tel).channels
    rel = float(np.max(np.abs(a["patch_area"] - b["patch_area"])) / a["patch_area"].max())
    # Area is linear in Fz; the 0.3 bar x 1 deg grid interpolates its curvature in p and camber.
    record("footprint map vs toroidal patch sampled on it: area", rel, 5e-3, "rel")
    assert np.max(np.abs(a["T_tread_surface"] - b["T_tread_surface"])) < 0.01
    # negative camber served by the mirrored positive-camber map
    assert (b["patch_y_centre"] > 0).any() and (b["patch_y_centre"] < 0).any()


def test_outside_the_map_is_an_error_unless_clamped(tmp_path):
    rear = tirelab.Tire.load("rear_180_55_ZR17")
    df = toroidal_footprints(rear, [500, 1000, 1500], [1.8, 2.2], [0, 30, 60])
    tel = constant_telemetry(2.0, Fz=2000.0, vx=20.0, omega=60.0)
    with pytest.raises(SimulationError, match=r"row 0 \(t = 0.000 s\): Fz \[N\] = 2000.* outside the measured footprints"):
        tirelab.simulate_thermal(map_tire(tmp_path, df), tel)
    res = tirelab.simulate_thermal(map_tire(tmp_path, df, clamp=True), tel)
    assert res.channels["patch_area"].iloc[-1] == pytest.approx(df["area[cm^2]"].iloc[-3:].max() / 1e4, rel=0.3)


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.assign(**{"area[cm^2]": d["area[cm^2]"] * 10}), "area exceeds length * width"),
    (lambda d: d.assign(**{c: d[c][::-1].to_numpy() for c in ("length[mm]", "width[mm]", "area[cm^2]")}),
     "shrinks as Fz grows"),
    (lambda d: d.iloc[:-1], "must form a full grid"),
    (lambda d: d.rename(columns={"width[mm]": "width"}), "column 'width' has no unit"),
    (lambda d: d.drop(columns=["y_centre[mm]"]), "missing column(s) y_centre"),
    (lambda d: d.assign(**{"Fz[N]": np.where(d.index == 0, -5.0, d["Fz[N]"])}), "row 0 (line 2): Fz must be positive"),
])
def test_inconsistent_maps_are_rejected(tmp_path, mutate, message):
    rear = tirelab.Tire.load("rear_180_55_ZR17")
    df = mutate(toroidal_footprints(rear, [500, 1000, 1500], [2.0], [0, 30]))
    with pytest.raises(FootprintError) as e:
        map_tire(tmp_path, df)
    assert "fp.csv" in str(e.value) and message in str(e.value)
