"""Benchmarks of the HOAP-3 world (issue: record all 24 sequences <= 30 s; simulation with
retina and neck PID >= 20x real time).

    python bench/bench_world.py

Prints the wall time to record the 24 shipped sequences (into a temporary folder), and the
simulation speed as a multiple of real time with the retina and neck PID on, beside the bare
physics measured in the same run as the baseline.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

from robots.env import Hoap3Env
from robots.record import record
from runio.process import flush_denormals


def sim_speed(steps: int = 600) -> tuple[float, float]:
    env = Hoap3Env()
    env.reset()
    q = env.home_arm.copy()
    t0 = time.perf_counter()
    for k in range(steps):
        q[0] = env.home_arm[0] + 0.3 * np.sin(k / 20)
        env.step(q)
    full = steps / env.cfg.control_hz / (time.perf_counter() - t0)
    m, d = env.model, env.data
    n = steps * env.substeps
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    bare = n * m.opt.timestep / (time.perf_counter() - t0)
    return full, bare


def main() -> None:
    flush_denormals()        # as the toolkit's commands run (runio.process)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        index = record(Path(tmp) / "demos", verbose=False)
        rec = time.perf_counter() - t0
    steps = sum(e["steps"] for e in index["sequences"])
    full, bare = sim_speed()
    print(f"record 24 sequences ({steps} control steps): {rec:.2f} s  (target <= 30 s)")
    print(f"simulation with retina + neck PID: {full:.0f}x real time  (target >= 20x)")
    print(f"bare physics (baseline, same run): {bare:.0f}x real time; "
          f"retina + PID + grasp checks cost {100 * (1 - full / bare):.0f}% of it")


if __name__ == "__main__":
    main()
