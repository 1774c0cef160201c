"""Regenerate the small committed models the tests use: tests/data/regression/checkpoint.*
(the first model, behind tests/test_regression.py) and tests/data/imitation/checkpoint.* (the
same continued with the demonstrator's RL, behind the recognition and bench-scenario tests).

    python tests/make_regression_checkpoint.py              # both
    python tests/make_regression_checkpoint.py imitation    # only the second, from the first

Runs `python train.py` (skipping the simulator evaluation) into a temporary run directory and
exports the trained weights without the optimizer state. The committed models predate the
defaults `model.seed=0` and `optim.is_lr_scale=0.1` (2026-12-17) and the imitation's extra
teaching (data/demos_setdown, 2026-12-17): they were made with seed 1, one learning rate for the
IS and the imitation on the paper's set alone, without the practice that follows it since
2026-12-18 (`OLD_DEFAULTS`), which the tests' figures were measured on. Rerun it
whenever data/demos/ or the model changes, then rerun the tests. The float sums, and so the
models, depend on the machine's BLAS (see README): the committed first model was made on an
Intel (SkylakeX OpenBLAS) VM, the imitation model from it on an AMD (Haswell OpenBLAS) one.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from mtrnn.brain import Brain

ROOT = Path(__file__).resolve().parent.parent

DEST = ROOT / "tests" / "data" / "regression" / "checkpoint"
IMITATION = ROOT / "tests" / "data" / "imitation" / "checkpoint"
OLD_DEFAULTS = ["model.seed=1", "optim.is_lr_scale=1.0", "data.extra=[]", "practice.rounds=0"]


def make(dest: Path, args: list[str], made_by: str) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, str(ROOT / "train.py"), *args, *OLD_DEFAULTS,
                        "eval.execute=false",
                        f"data.root={ROOT}/data/demos", f"hydra.run.dir={tmp}/run"], cwd=tmp,
                       check=True)
        brain, _, meta = Brain.load(Path(tmp) / "run" / "checkpoint")
    dest.parent.mkdir(parents=True, exist_ok=True)
    for p in dest.parent.glob("checkpoint*"):
        p.unlink()
    brain.save(dest, extra_meta={"epoch": meta["epoch"], "made_by": made_by})
    print(f"wrote {dest}.json and its tensors")


def main() -> None:
    if sys.argv[1:] != ["imitation"]:
        make(DEST, ["name=regression"], "train.py name=regression")
    make(IMITATION, ["experiment=imitate_rl", f"init_from={DEST.parent}"],
         "train.py experiment=imitate_rl init_from=tests/data/regression")


if __name__ == "__main__":
    main()
