"""The source paper's three tests, ridden as the shipped studies
(`paper_test_1_lines`, `paper_test_2_swingarm`, `paper_test_3_fork`): the
rear mean |Fx|, |Fy| and mean speed on the two lines against its Table 4,
the direction of its tread temperature findings (line, fork angle,
swingarm), each study's report (its pair figure in the paper's style, with
a zoom, and Table 4; the pair figures copied to docs/figures/paper_test_*_pair.png),
and figures like its Figs 6-8 (docs/figures/ride_*.png).

Run: .venv/bin/python scripts/paper_comparison.py [RESULTS_DIR]   (default paper-results/)
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from tirelab.report import write_report  # noqa: E402
from tirelab.study import Store, Study  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "figures"
#: The paper's Table 4 (path A the tighter, B the wider): rear mean |Fx|, |Fy| (N), mean speed (m/s).
TABLE4 = {"tight": (437.1, 299.6, 11.56), "wide": (395.8, 336.3, 10.32)}
TESTS = ("paper_test_1_lines", "paper_test_2_swingarm", "paper_test_3_fork")
LAYERS = ("T_tread_surface", "T_tread_core", "T_tread_base")
#: Temperatures are compared at this time, within every ride (the lines take different times), s.
COMMON = 45.0


def main(results: Path) -> dict:
    out, rides = {}, {}
    for name in TESTS:
        study = Study.load(name)
        table = study.run(results / name)
        write_report(results / name)
        OUT.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(results / name / "figures" / "pair.png", OUT / f"{name}_pair.png")
        store = Store(results / name)
        for case, (_, row) in zip(study.cases, table.iterrows()):
            assert not row["crashed"], (name, case.values, row["crash"])
            bike = case.resolved["bike"]["name"]
            line = case.resolved["maneuver"]["line"]
            ch = store.channels(case.key)
            rides[(bike, line)] = ch
            out[f"{bike} {line}"] = {
                "rear mean |Fx| [N]": round(row["rear.mean_abs_Fx[N]"], 1),
                "rear mean |Fy| [N]": round(row["rear.mean_abs_Fy[N]"], 1),
                "mean speed [m/s]": round(row["mean_speed[m/s]"], 2),
                "duration [s]": round(row["duration[s]"], 1),
                **{f"rear {c} at {COMMON} s [degC]": round(float(ch[f"rear.{c}"].loc[:COMMON].iloc[-1] - 273.15), 2)
                   for c in LAYERS},
            }
    out["paper Table 4 (tight, wide)"] = TABLE4
    figures(rides)
    return out


def figures(rides: dict) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 2, figsize=(13, 8))
    for line, ls in (("tight", "-"), ("wide", "--")):
        ch = rides[("pre_moto3", line)]
        axes[0, 0].plot(ch["x"], ch["y"], ls, label=f"{line} line")
        for c, color in zip(LAYERS, ("C0", "C1", "C2")):
            axes[0, 1].plot(ch.index, ch[f"rear.{c}"] - 273.15, ls, color=color, label=f"{c[2:]}, {line}")
        axes[1, 0].plot(ch.index, ch["rear.Fx"], ls, lw=0.6, label=f"Fx, {line}")
        axes[1, 1].plot(ch.index, ch["rear.Fy"], ls, lw=0.6, label=f"Fy, {line}")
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
            ch = rides[(bike, "tight")]
            for c, color in zip(LAYERS, ("C0", "C1", "C2")):
                ax.plot(ch.index, ch[f"rear.{c}"] - 273.15, ls, color=color, label=f"{c[2:]}, {bike}")
        ax.set(title=title, xlabel="t [s]", ylabel="T [degC]")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "ride_setups.png", dpi=110)


if __name__ == "__main__":
    json.dump(main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "paper-results"), sys.stdout, indent=1)
    print()
