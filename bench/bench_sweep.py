"""A pipeline sweep over model seeds, one job after another against the jobs in parallel
(Hydra's joblib launcher, `hydra/launcher=local`), on this machine: wall times and their ratio,
then the sweep report's table of each (`python -m apps.report`).

    python bench/bench_sweep.py [--seeds 8] [--out multirun/bench_sweep]

The sequential sweep runs each job on `threads=2` (the default), the parallel one runs
min(seeds, cores) jobs at once on `threads=1` each (the float sums, and so the models, differ
between the two). Jobs run in a scratch folder, so `outputs/latest` is left alone.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def sweep(seeds: int, folder: Path, extra: list[str]) -> float:
    args = [sys.executable, str(ROOT / "train.py"), "-m", "experiment=pipeline",
            "model.seed=" + ",".join(map(str, range(seeds))), f"data.root={ROOT}/data/demos",
            f"hydra.sweep.dir={folder}", *extra]
    with tempfile.TemporaryDirectory() as cwd:
        t0 = time.perf_counter()
        r = subprocess.run(args, cwd=cwd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"sweep failed ({' '.join(extra)}):\n{r.stderr[-3000:]}")
    return wall


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--out", default=str(ROOT / "multirun" / "bench_sweep"))
    a = ap.parse_args()
    out = Path(a.out)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    seq = sweep(a.seeds, out / "sequential", [])
    par = sweep(a.seeds, out / "parallel", ["hydra/launcher=local", "threads=1"])
    print(f"{a.seeds} pipeline jobs (train, imitate RL, plan left) on {cores} cores:")
    print(f"  one after another, threads=2: {seq:7.1f} s ({seq / a.seeds:.1f} s a job)")
    print(f"  in parallel (joblib, {min(a.seeds, cores)} at once), threads=1: {par:7.1f} s "
          f"({seq / par:.2f}x the sequential sweep)")
    from apps.sweep_report import report
    for name in ("sequential", "parallel"):
        print(f"\n{name} ({out / name}):\n{report(out / name)}")


if __name__ == "__main__":
    main()
