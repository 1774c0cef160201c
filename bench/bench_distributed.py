"""Data-parallel training (`loop.distributed`, torchrun) on the large corpus: the epoch time of
one process against two ranks on this machine, and that they train the same model.

    python bench/bench_distributed.py [--epochs 100] [--corpus data/demos_large]

The corpus is recorded first if it is missing (`python -m robots.record corpus=large`, ~1 min).
Each run trains RK, UK, UL on its 114 sequences with the evaluation off; the figure is the
training loop's wall time per epoch from `summary.json` (TPM training and start-up apart).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def train(args: list[str], ranks: int, folder: Path) -> dict:
    pre = [sys.executable, "-m", "torch.distributed.run", "--standalone",
           f"--nproc_per_node={ranks}"] if ranks else [sys.executable]
    extra = ["loop.distributed=true"] if ranks else []
    t0 = time.perf_counter()
    r = subprocess.run([*pre, str(ROOT / "train.py"), *args, *extra,
                        f"hydra.run.dir={folder}"], capture_output=True, text=True,
                       cwd=folder.parent)
    if r.returncode != 0:
        sys.exit(f"training failed ({ranks} ranks):\n{r.stderr[-3000:]}")
    s = json.loads((folder / "summary.json").read_text())
    s["command_s"] = time.perf_counter() - t0
    return s


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--epochs", type=int, default=100)
    ap.add_argument("--corpus", default=str(ROOT / "data" / "demos_large"))
    a = ap.parse_args()
    corpus = Path(a.corpus)
    if not (corpus / "index.json").is_file():
        subprocess.run([sys.executable, "-m", "robots.record", "corpus=large", "--out",
                        str(corpus), "--quiet"], check=True, cwd=ROOT)
    n = len(json.loads((corpus / "index.json").read_text())["sequences"])
    base = [f"data.root={corpus}", f"loop.epochs={a.epochs}", "eval.execute=false",
            "eval.recognize=false", "eval.is_map_n=2", f"loop.checkpoint_every={a.epochs}"]
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    runs = {"1 process, threads=2": (["threads=2"], 0),
            "1 process, threads=1": (["threads=1"], 0),
            "2 ranks (torchrun), threads=1 each": (["threads=1"], 2)}
    with tempfile.TemporaryDirectory() as tmp:
        out = {name: train([*base, *args], ranks, Path(tmp) / f"run{i}")
               for i, (name, (args, ranks)) in enumerate(runs.items())}
    first = next(iter(out.values()))
    print(f"training on {corpus} ({n} sequences recorded; {a.epochs} epochs, numba backend, "
          f"{cores} cores):")
    for name, s in out.items():
        ms = 1000 * s["wall_s"] / s["epochs"]
        print(f"  {name:36s} {ms:6.1f} ms/epoch  ({first['wall_s'] / s['wall_s']:.2f}x the "
              f"first; command {s['command_s']:.0f} s; MSE {s['mse']:.6f})")


if __name__ == "__main__":
    main()
