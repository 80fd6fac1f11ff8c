"""Thermal model benchmark: simulated seconds per wall second, nanoseconds
per node update and peak memory, for a 60 s slalom and a 2700 s race, in
the averaged (16 ribs) and rotating (16 ribs x 180 sectors) modes.

Run: make bench   (or .venv/bin/python benchmarks/thermal_bench.py [--quick])
"""

from __future__ import annotations

import argparse
import platform
import resource
import subprocess
import time

import tirelab


def machine() -> str:
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        cpu = platform.processor() or "unknown CPU"
    return f"{cpu}, {subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()} cores, {platform.system()}"


def peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="race of 300 s instead of 2700 s")
    args = ap.parse_args()
    tire = tirelab.Tire.load("rear_180_55_ZR17")
    race_s = 300.0 if args.quick else 2700.0
    runs = {"slalom 60 s": tirelab.maneuvers.slalom(duration=60.0)["rear"],
            f"race {race_s:.0f} s": tirelab.maneuvers.slalom(duration=race_s, speed=25.0, cone_spacing=30.0)["rear"]}
    print(f"machine: {machine()}")
    print(f"{'case':<16} {'mode':<28} {'dt[s]':>6} {'sim s/wall s':>13} {'ns/node update':>15} {'peak RSS[MiB]':>14}")
    for case, tel in runs.items():
        for mode, sectors in (("averaged 16 ribs", 1), ("rotating 16 ribs x 180 sect", 180)):
            if sectors > 1 and tel.duration > 600 and args.quick:
                continue
            tirelab.simulate_thermal(tire, tel.__class__(tel.data.iloc[:200], tel.source), ribs=16, sectors=sectors)
            start = time.perf_counter()
            res = tirelab.simulate_thermal(tire, tel, ribs=16, sectors=sectors)
            wall = time.perf_counter() - start
            dt = res.settings["dt[s]"]
            nodes = res.final.size
            steps = tel.duration / dt
            print(f"{case:<16} {mode:<28} {dt:>6.3f} {tel.duration / wall:>13.0f} {wall / (steps * nodes) * 1e9:>15.1f} "
                  f"{peak_rss_mib():>14.0f}")


if __name__ == "__main__":
    main()
