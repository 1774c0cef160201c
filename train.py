"""Train the TPMs and the MTRNN on the HOAP-3 demonstrations.

    python train.py                       # shipped defaults: RK, UK, UL, self + demonstrator
    python train.py optim=sgd optim.lr=0.0005 loop.epochs=12000   # the paper's plain GD
    python train.py resume=true           # continue outputs/latest from its last checkpoint

Writes outputs/<date>/<time>_<name>/ (checkpoint, summary.json, TensorBoard logs in tb/) and
points outputs/latest at it.
"""

from __future__ import annotations

import logging
import os
import sys
from pathlib import Path

# Before torch loads: its idle OpenMP thread would spin ~8 ms after each parallel op on the
# core the training pass's second lane needs; a short spin instead (mtrnn/threads.py).
os.environ.setdefault("GOMP_SPINCOUNT", "3000")

import hydra  # noqa: E402
from hydra.core.config_store import ConfigStore  # noqa: E402
from hydra.core.hydra_config import HydraConfig  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402

from mtrnn.app import TrainApp, run, validate  # noqa: E402
from runio.cli import guarded  # noqa: E402
from runio.overrides import check_overrides  # noqa: E402

ConfigStore.instance().store(name="train_schema", node=TrainApp)


@hydra.main(version_base=None, config_path="conf", config_name="train")
def main(cfg: DictConfig) -> None:
    app: TrainApp = OmegaConf.to_object(cfg)
    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    # config, data, checkpoint or divergence problems: one line, exit 2 (runio.cli)
    guarded("train.py", lambda: run(app, run_dir,
                                    outputs=Path(hydra.utils.get_original_cwd()) / "outputs",
                                    log=logging.getLogger("run").info),
            run_dir, run_dir / f"{hc.job.name}.log")


if __name__ == "__main__":
    check_overrides(sys.argv[1:], "train", "train.py", validate=validate)
    main()
