"""Regenerate tests/data/regression/checkpoint.{safetensors,json}, the small committed model
behind tests/test_regression.py.

    python tests/make_regression_checkpoint.py

Runs `python train.py` on the shipped defaults (skipping the simulator evaluation) into a
temporary run directory and exports the trained weights without the optimizer state. Rerun it
whenever data/demos/ or the model changes, then rerun tests/test_regression.py.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from mtrnn.brain import Brain  # noqa: E402

DEST = ROOT / "tests" / "data" / "regression" / "checkpoint"


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, str(ROOT / "train.py"), "name=regression",
                        "eval.execute=false", f"data.root={ROOT}/data/demos",
                        f"hydra.run.dir={tmp}/run"], cwd=tmp, check=True)
        brain, _, meta = Brain.load(Path(tmp) / "run" / "checkpoint")
    DEST.parent.mkdir(parents=True, exist_ok=True)
    brain.save(DEST, extra_meta={"epoch": meta["epoch"], "made_by": "train.py name=regression"})
    print(f"wrote {DEST}.safetensors / .json")


if __name__ == "__main__":
    main()
