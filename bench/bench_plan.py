"""Benchmarks of planning (issue: one goal=left plan with 32 starts <= 5 s; the whole 11 x 11
IIS map <= 60 s; paper: ~50 min for one start).

    python bench/bench_plan.py [--checkpoint tests/data/regression]

Times the batched initial-state search with the shipped planner defaults on the committed
regression model (or the checkpoint given), beside one start searched alone as the baseline
measured in the same run, and prints the plans found.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from mtrnn.brain import Brain
from mtrnn.planner import PlannerConfig, goal_of, grid_starts, search
from robots.goal import GoalConfig, goal_observation
from runio.process import flush_denormals

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    flush_denormals()        # as the toolkit's commands run (runio.process)
    ap = argparse.ArgumentParser()
    ap.add_argument("--checkpoint", default=str(ROOT / "tests" / "data" / "regression"))
    brain = Brain.from_run(ap.parse_args().checkpoint)
    goal = goal_of(goal_observation(GoalConfig()), brain)
    cfg = PlannerConfig()
    one = search(brain, goal, PlannerConfig(starts=1))
    print(f"one start alone (baseline): {one['wall_s']:.2f} s; "
          f"{cfg.iterations} iterations, learned actions {brain.actions}")
    t = time.perf_counter()
    res = search(brain, goal, cfg)
    wall = time.perf_counter() - t
    plans = ", ".join(f"{p['label']} ({p['starts']} starts, d {p['distance']:.4f})"
                      for p in res["plans"]) or "none"
    print(f"goal=left, {cfg.starts} starts batched: {wall:.2f} s (target <= 5 s; "
          f"{cfg.starts * one['wall_s'] / wall:.1f}x the starts one by one); plans: {plans}")
    t = time.perf_counter()
    iis = search(brain, goal, cfg, start_activations=grid_starts(11))
    wall = time.perf_counter() - t
    ok = sum(1 for lab, r in zip(iis["labels"], iis["reached"], strict=True)
             if r and lab in ("RL", "UL"))
    print(f"IIS map, 121 starts: {wall:.1f} s (target <= 60 s); {ok}/121 converge to RL or UL")


if __name__ == "__main__":
    main()
