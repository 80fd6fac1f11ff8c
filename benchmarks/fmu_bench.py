"""The FMU's real-time figures: communication steps per second through
FMPy (the Python importer: ctypes per call) at the mechanics' rate (1 ms,
inputs set and all outputs read every step) and at the thermal model's
(0.1 s), and the native figures of `crates/tirelab-fmu/examples/fmu_steps.rs`
(no importer). Run: python benchmarks/fmu_bench.py"""

import platform
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from tirelab import _core, fmu


def main():
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_implementation()} {platform.python_version()}")
    with tempfile.TemporaryDirectory() as d:
        path = fmu.export("rear_180_55_ZR17", Path(d) / "rear.fmu")
        md = read_model_description(str(path))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        ivr = [vr[n] for n in _core.WHEEL_INPUTS]
        ovr = [v.valueReference for v in md.modelVariables if v.causality == "output"]
        for h, steps in ((1e-3, 20_000), (0.1, 300)):
            f = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier="tirelab_tire",
                          instanceName="bench")
            f.instantiate()
            f.enterInitializationMode()
            f.exitInitializationMode()
            start = time.perf_counter()
            for k in range(steps):
                t = k * h
                f.setFloat64(ivr, [1200 + 300 * np.sin(t), 30.0, 0.02, 0.01 * np.cos(2 * t), 0.6 * np.sin(0.5 * t), 298.0, 315.0])
                f.doStep(t, h)
                f.getFloat64(ovr, len(ovr))
            wall = time.perf_counter() - start
            f.terminate()
            f.freeInstance()
            print(f"FMPy, communication step {h:g} s: {steps / wall:9.0f} steps/s, {steps * h / wall:8.0f} simulated s "
                  f"per wall s ({steps} steps)")
    root = Path(__file__).resolve().parent.parent
    r = subprocess.run(["cargo", "run", "--release", "--quiet", "-p", "tirelab-fmu", "--example", "fmu_steps"],
                       cwd=root, capture_output=True, text=True)
    print("native (no importer):\n" + (r.stdout or r.stderr).rstrip())


if __name__ == "__main__":
    main()
