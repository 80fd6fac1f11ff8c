"""The source paper's slalom, ridden: rear mean |Fx|, |Fy| and mean speed on
the two lines against its Table 4, and the direction of its tread
temperature findings (line, fork angle, swingarm), with figures like its
Figs 6-8 (docs/figures/ride_*.png). Run: .venv/bin/python scripts/paper_comparison.py"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from tirelab.vehicle import maneuvers as mv  # noqa: E402
from tirelab.vehicle.rides import ride  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "figures"
#: The paper's Table 4 (path A the tighter, B the wider): rear mean |Fx|, |Fy| (N), mean speed (m/s).
TABLE4 = {"tight": (437.1, 299.6, 11.56), "wide": (395.8, 336.3, 10.32)}
CONES = 30
LAYERS = ("T_tread_surface", "T_tread_core", "T_tread_base")
#: Temperatures are compared at this time, within every ride (the lines take different times), s.
COMMON = 45.0


def run(bike: str, line: str):
    r = ride(bike, mv.slalom(line=line, cones=CONES))
    assert r.crashed is None, (bike, line, r.crashed)
    return r


def main() -> dict:
    rides = {("pre_moto3", "tight"): run("pre_moto3", "tight"), ("pre_moto3", "wide"): run("pre_moto3", "wide"),
             ("pre_moto3_fork_24.8", "tight"): run("pre_moto3_fork_24.8", "tight"),
             ("pre_moto3_swingarm_526", "tight"): run("pre_moto3_swingarm_526", "tight")}
    out = {}
    for (bike, line), r in rides.items():
        f = r.rear.forces
        out[f"{bike} {line}"] = {
            "rear mean |Fx| [N]": round(float(f["Fx"].abs().mean()), 1),
            "rear mean |Fy| [N]": round(float(f["Fy"].abs().mean()), 1),
            "mean speed [m/s]": round(float(r.vehicle["speed"].mean()), 2),
            "duration [s]": round(float(r.vehicle.index[-1]), 1),
            **{f"rear {c} at {COMMON} s [degC]": round(float(f[c].loc[:COMMON].iloc[-1] - 273.15), 2) for c in LAYERS},
            "realtime factor": round(float(r.vehicle.index[-1] / r.wall_time), 1),
        }
    OUT.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 2, figsize=(13, 8))
    for line, ls in (("tight", "-"), ("wide", "--")):
        r = rides[("pre_moto3", line)]
        axes[0, 0].plot(r.vehicle["x"], r.vehicle["y"], ls, label=f"{line} line")
        for c, color in zip(LAYERS, ("C0", "C1", "C2")):
            f = r.rear.forces
            axes[0, 1].plot(f.index, f[c] - 273.15, ls, color=color, label=f"{c[2:]}, {line}")
        axes[1, 0].plot(r.rear.forces.index, r.rear.forces["Fx"], ls, lw=0.6, label=f"Fx, {line}")
        axes[1, 1].plot(r.rear.forces.index, r.rear.forces["Fy"], ls, lw=0.6, label=f"Fy, {line}")
    cones = rides[("pre_moto3", "tight")].maneuver.cones
    axes[0, 0].plot(cones[:, 0], cones[:, 1], "k^", ms=4, label="cones")
    axes[0, 0].set(title="paths (like the paper's Fig. 6b)", xlabel="x [m]", ylabel="y [m]")
    axes[0, 1].set(title="rear tread layers, both lines (Fig. 6a)", xlabel="t [s]", ylabel="T [degC]")
    axes[1, 0].set(title="rear Fx (Fig. 6c)", xlabel="t [s]", ylabel="N")
    axes[1, 1].set(title="rear Fy (Fig. 6d)", xlabel="t [s]", ylabel="N")
    for ax in axes.flat:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "ride_lines.png", dpi=110)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.3))
    for ax, other, title in ((axes[0], "pre_moto3_fork_24.8", "fork angle 19.8 vs 24.8 deg (Fig. 7)"),
                             (axes[1], "pre_moto3_swingarm_526", "swingarm 506 vs 526 mm (Fig. 8)")):
        for bike, ls in (("pre_moto3", "-"), (other, "--")):
            f = rides[(bike, "tight")].rear.forces
            for c, color in zip(LAYERS, ("C0", "C1", "C2")):
                ax.plot(f.index, f[c] - 273.15, ls, color=color, label=f"{c[2:]}, {bike}")
        ax.set(title=title, xlabel="t [s]", ylabel="T [degC]")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "ride_setups.png", dpi=110)
    return out


if __name__ == "__main__":
    json.dump(main(), sys.stdout, indent=1)
    print()
