"""Ride benchmark: the Pre-Moto3 through a 60 s slalom (wide line, 36
cones), both tires coupled (Magic Formula with relaxation at 1 kHz, 16-rib
thermal model at 10 Hz), 1 ms multibody steps: simulated seconds per wall
second, and microseconds per step split into the multibody (MuJoCo's
mj_step1 + mj_step2), the core's one call per step (rider, contact, both
tires, drive, brakes, aero, the thermal steps amortized; `BikeStepper.step`),
and within it the rider, the contact and tires (their thermal steps also
measured alone) and the rest, timed in the core; peak memory of this process.

Run: make bench   (or .venv/bin/python benchmarks/ride_bench.py)
"""

from __future__ import annotations

import json
import resource
import time

import mujoco

from tirelab import _core
from tirelab.coupled import MECHANICS_DT, _component_configs
from tirelab.vehicle import Bike
from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle import rides
from tirelab.vehicle.multibody import Multibody

N = 20000


def per_call(f, n=N) -> float:
    start = time.perf_counter()
    for _ in range(n):
        f()
    return (time.perf_counter() - start) / n * 1e6


def main() -> dict:
    bike = Bike.load("pre_moto3")
    man = mv.slalom(line="wide", cones=36)
    rides.ride(bike, man, duration="60 s", ribs=16)  # a first ride warms the caches up
    t0 = time.perf_counter()
    r = rides.ride(bike, man, duration="60 s", ribs=16)
    total = time.perf_counter() - t0  # the whole call and its loop (r.wall_time) from the same ride
    assert r.crashed is None
    simulated = float(r.vehicle.index[-1])

    mb = Multibody(bike, timestep=1e-3, energy=True)
    rides._place(mb, man)
    m, d = mb.model, mb.data
    multibody = per_call(lambda: (mujoco.mj_step1(m, d), mujoco.mj_step2(m, d)))

    configs = [_component_configs(bike.tires[e], "mf", True, True, 16, 0.1, 298.15, MECHANICS_DT) for e in ("front", "rear")]
    cfg = rides._config(bike, mb, man, rides._gains(bike, None), 298.15, 308.15, 0.01)
    stepper = _core.BikeStepper(cfg.to_json(), configs[0][1], configs[0][2], configs[1][1], configs[1][2], 0.0)
    rides._place(mb, man)
    mujoco.mj_step1(m, d)
    args = (d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qfrc_applied, d.xfrc_applied, 1e-3)
    core_step = per_call(lambda: stepper.step(*args))
    rider, tires, rest = (x / N * 1e6 for x in stepper.timing())
    thermal = [_core.ThermalStepper(c[1], 0.0) for c in configs]
    sample = dict(Fz=900.0, Fx=100.0, Fy=300.0, vx=12.0, slip_ratio=0.02, slip_angle=0.02, omega=40.0, camber=0.4,
                  T_air=298.15, T_track=308.15)
    thermal_step = sum(per_call(lambda t=t: t.step(**sample), n=2000) for t in thermal)
    out = {
        "simulated_s_per_wall_s": round(simulated / total, 1),
        "loop_simulated_s_per_wall_s": round(simulated / r.wall_time, 1),
        "us_per_step": {
            "whole ride (loop)": round(r.wall_time / (simulated / 1e-3) * 1e6, 2),
            "multibody (mj_step1 + mj_step2)": round(multibody, 2),
            "core call from Python (all below and the binding)": round(core_step, 2),
            "  rider": round(rider, 2),
            "  contact and both tires (mechanics, thermal amortized)": round(tires, 2),
            "    of which both thermal steps (16 ribs, measured alone, per 1 ms step)": round(thermal_step / 100, 2),
            "  drive, brakes, aero, work ledger, record": round(rest, 2),
            "  binding (arrays in, forces out)": round(core_step - rider - tires - rest, 2),
        },
        "peak_rss_MB": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
    }
    return out


if __name__ == "__main__":
    print(json.dumps(main(), indent=1))
