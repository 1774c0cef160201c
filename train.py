"""Train the TPMs and the MTRNN on the HOAP-3 demonstrations.

    python train.py                       # shipped defaults: RK, UK, UL, self + demonstrator
    python train.py optim=sgd loop.epochs=12000   # the paper's plain GD (lr 0.02, no clip)
    python train.py resume=true           # continue outputs/latest from its last checkpoint

Writes outputs/<date>/<time>_<name>/ (checkpoint, summary.json, TensorBoard logs in tb/) and
points outputs/latest at it.
"""

from apps.cli import main

if __name__ == "__main__":
    main("train")
