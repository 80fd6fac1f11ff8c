"""Figures of docs/validation.md (the source document's qualitative results and
the brush model against the analytic brush). Run: .venv/bin/python scripts/validation_figures.py"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "verification"))
from test_brush import A, B, FZ, MU, analytic, spec, texture_brush  # noqa: E402
from test_coupling import REAR, kinematics  # noqa: E402

from tirelab import plots  # noqa: E402
from tirelab.brush import Brush  # noqa: E402
from tirelab.coupled import simulate_tire  # noqa: E402
from tirelab.magic_formula import MagicFormula  # noqa: E402

OUT = ROOT / "docs" / "figures"


def heating_and_cooling():
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.3))
    for v in (40, 80, 120):
        for mech, ls in (("mf", "-"), ("brush", "--")):
            r = simulate_tire(REAR, kinematics([(60, 1100, v / 3.6, 0.0, np.radians(3), 0.0)]), mechanics=mech)
            c = r.channels
            ax1.plot(c.index, c["T_tread_core"] - 273.15, ls, label=f"{v} km/h, {mech}")
    ax1.set(title="constant slip 3 deg, 1100 N: tread core heats faster with speed", xlabel="t [s]", ylabel="T tread core [degC]")
    ax1.legend(fontsize=8)
    for mech, ls in (("mf", "-"), ("brush", "--")):
        r = simulate_tire(REAR, kinematics([(60, 1100, 25.0, 0.0, np.radians(4), 0.0), (120, 1100, 25.0, 0.0, 0.0, 0.0)]),
                          mechanics=mech)
        c = r.channels
        for name, color in (("T_tread_surface", "tab:red"), ("T_belt", "tab:blue")):
            ax2.plot(c.index, c[name] - 273.15, ls, color=color, label=f"{name[2:]}, {mech}")
    ax2.axvline(60, color="k", lw=0.8)
    ax2.set(title="4 deg for 60 s, then free rolling at 90 km/h: it cools", xlabel="t [s]", ylabel="T [degC]")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "coupled_heating_cooling.png", dpi=100)


def contact_area():
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    mpds = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.5]
    nominal = 2 * 0.06 * 2 * 0.04
    for k, label in ((8e8, "tread 8e8 N/m^3"), (3.2e9, "tread 3.2e9 N/m^3 (stiffer)")):
        areas = []
        for m in mpds:
            out = texture_brush(m, k_vertical=k).run(fz=np.full(80, 4000.0), vx=60 / 3.6, a=0.06, b=0.04, dt=6e-3)
            areas.append(out["contact_area"].iloc[10:].mean() / nominal * 100)
        ax1.plot(mpds, areas, "o-", label=label)
    ax1.set(title="real contact area, Fz = 4 kN, 60 km/h", xlabel="mean profile depth [mm]", ylabel="share of the nominal patch [%]")
    ax1.legend()
    speeds = [10, 30, 60, 90, 130]
    areas = []
    for v in speeds:
        # The same 8 m of road at each speed, so that each point samples as much texture.
        out = texture_brush(0.8).run(fz=np.full(80, 4000.0), vx=v / 3.6, a=0.06, b=0.04, dt=8.0 / (v / 3.6) / 80)
        areas.append(out["contact_area"].iloc[10:].mean() / nominal * 100)
    ax2.plot(speeds, areas, "o-")
    ax2.set(title="MPD 0.8 mm: the tread stiffens with speed (SLS)", xlabel="speed [km/h]", ylabel="share of the nominal patch [%]")
    fig.tight_layout()
    fig.savefig(OUT / "brush_contact_area.png", dpi=100)


def brush_vs_analytic():
    brush = Brush(spec(100))
    alphas = np.radians(np.linspace(0.05, 50, 60))  # to full sliding (theta tan(alpha) = 1 at 38.7 deg)
    rows = [brush.steady(fz=FZ, vx=20.0, a=A, b=B, alpha=a) for a in alphas]
    fy_ref, mz_ref = analytic(np.tan(alphas))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    ax1.plot(np.degrees(alphas), [-r["Fy"] for r in rows], "o", ms=3, label="transient brush, steady state (100 bristles)")
    ax1.plot(np.degrees(alphas), fy_ref, "-", label="analytic brush (Pacejka 3.25)")
    ax1.axhline(MU * FZ, color="k", lw=0.6, ls=":")
    ax1.set(xlabel="alpha [deg]", ylabel="-Fy [N]")
    ax1.legend(fontsize=8)
    ax2.plot(np.degrees(alphas), [r["Mz"] for r in rows], "o", ms=3)
    ax2.plot(np.degrees(alphas), mz_ref, "-")
    ax2.set(xlabel="alpha [deg]", ylabel="Mz [N m]")
    fig.suptitle("elastic bristles, parabolic pressure, constant mu = 1.2, Fz = 2 kN, a = 50 mm")
    fig.tight_layout()
    fig.savefig(OUT / "brush_vs_analytic.png", dpi=100)


def mf_curves():
    mf = MagicFormula.load("rear_180_55_ZR17")
    curves = mf.curves(cambers=np.radians([0, 30, 50]))
    plots.mechanics_curves(curves, "rear_180_55_ZR17.tir (MF 6.1, motorcycle camber term)", path=OUT / "mf_rear_curves.png")


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    heating_and_cooling()
    contact_area()
    brush_vs_analytic()
    mf_curves()
    print(f"figures in {OUT}")
