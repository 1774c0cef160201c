"""Benchmark of the partner-aware loop (selector/): the intention evidence's update per control
step (target <= 5 ms on one core) and the whole loop — physics, retina, neck PID, the MTRNN's
evidence and acting, the fields — as a multiple of real time (target >= 5x), with each part's
share measured in the same run.

    python bench/bench_selector.py [--checkpoint tests/data/imitation] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import torch

from mtrnn.brain import Brain
from mtrnn.evidence import IntentionEvidence
from robots.demonstrator import Demonstrator
from robots.env import Hoap3Env
from runio.process import flush_denormals
from selector.architecture import build
from selector.intentions import goals, intentions
from selector.loop import Bench, LoopConfig
from selector.task import load_task

ROOT = Path(__file__).resolve().parent.parent
TASKS = ("complete_left_u", "imitate_ul", "error_left")


def evidence_per_step(brain, frames, repeats: int) -> float:
    """Median ms of one `IntentionEvidence.observe` over a recorded watch."""
    times = []
    for _ in range(repeats):
        ev = IntentionEvidence(brain)
        for o in frames:
            t0 = time.perf_counter()
            ev.observe(o.P, o.Vd, o.Vv)
            times.append(time.perf_counter() - t0)
    return 1000 * float(np.median(times))


def main() -> None:
    flush_denormals()        # as the toolkit's commands run (runio.process)
    ap = argparse.ArgumentParser()
    ap.add_argument("--checkpoint", default=str(ROOT / "tests" / "data" / "imitation"))
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    torch.set_num_threads(1)
    brain = Brain.from_run(a.checkpoint)
    print(f"model {a.checkpoint}: {len(brain.actions)} intentions {brain.actions}; "
          f"torch threads 1")

    env = Hoap3Env()
    env.reset(mode="other")
    demo = Demonstrator(env)
    demo.begin("UL")
    frames, t0 = [], time.perf_counter()
    while (o := demo.step()) is not None:
        frames.append(o)
    world_ms = 1000 * (time.perf_counter() - t0) / len(frames)
    ev_ms = evidence_per_step(brain, frames, a.repeats)
    print(f"evidence update per control step: {ev_ms:.2f} ms (target <= 5 ms); the world's "
          f"step (physics, retina, neck PID, the demonstrator): {world_ms:.2f} ms")

    arch_cfg = build(intentions(brain), list(goals()))
    for name in TASKS:
        task = load_task(ROOT / "conf" / "task" / f"{name}.yaml")
        walls, steps = [], 0
        for _ in range(a.repeats):
            b = Bench(task, brain, arch_cfg, LoopConfig())
            fields_t = [0.0]
            step = b.arch.step

            def timed(step=step, acc=fields_t):
                t = time.perf_counter()
                step()
                acc[0] += time.perf_counter() - t

            b.arch.step = timed
            t0 = time.perf_counter()
            tl, _ = b.run()
            walls.append((time.perf_counter() - t0, fields_t[0]))
            steps = tl["steps"]
        wall, fields = min(walls)
        sim_s = steps / env.cfg.control_hz
        print(f"{name:16s} {steps:4d} control steps ({sim_s:5.1f} s simulated) in {wall:5.2f} s: "
              f"{sim_s / wall:5.1f}x real time (target >= 5x); fields "
              f"{1000 * fields / steps:.2f} ms/step ({100 * fields / wall:.0f} %)")


if __name__ == "__main__":
    main()
