"""Train the TPMs and the MTRNN on the HOAP-3 demonstrations.

    python train.py                       # shipped defaults: RK, UK, UL, self + demonstrator
    python train.py optim=sgd optim.lr=0.0005 loop.epochs=12000   # the paper's plain GD
    python train.py resume=true           # continue outputs/latest from its last checkpoint

Writes outputs/<date>/<time>_<name>/ (checkpoint, summary.json, TensorBoard logs in tb/) and
points outputs/latest at it.
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from conf_choice import check_overrides
from mtrnn.app import TrainApp, run

ConfigStore.instance().store(name="train_schema", node=TrainApp)


@hydra.main(version_base=None, config_path="conf", config_name="train")
def main(cfg: DictConfig) -> None:
    app: TrainApp = OmegaConf.to_object(cfg)
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        run(app, run_dir, outputs=Path(hydra.utils.get_original_cwd()) / "outputs")
    except (ValueError, RuntimeError) as e:  # config, data, checkpoint or divergence problems
        print(f"train.py: error: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    check_overrides(sys.argv[1:], "train", "train.py")
    main()
