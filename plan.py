"""Plan by searching the MTRNN's initial state for a goal, then enact each plan in MuJoCo.

    python plan.py goal=left                      # loads outputs/latest
    python plan.py goal=knocked_right checkpoint=outputs/2026-12-13/10-00-00_train
    python plan.py goal=left planner.optim=sgd planner.lr=0.2 planner.iterations=2000 \
        planner.softmin=0                                                           # paper

Goals are conf/goal/*.yaml. Writes outputs/<date>/<time>_plan_<goal>/ (summary.json, tb/).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from mtrnn.plan_app import PlanApp, run, validate
from runio.cli import guarded
from runio.overrides import check_overrides

ConfigStore.instance().store(name="plan_schema", node=PlanApp)


@hydra.main(version_base=None, config_path="conf", config_name="plan")
def main(cfg: DictConfig) -> None:
    app: PlanApp = OmegaConf.to_object(cfg)
    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    # goal, checkpoint or config problems: one line, exit 2 (runio.cli)
    guarded("plan.py", lambda: run(app, run_dir, log=logging.getLogger("run").info), run_dir,
            run_dir / f"{hc.job.name}.log")


if __name__ == "__main__":
    check_overrides(sys.argv[1:], "plan", "plan.py", groups=("goal",), validate=validate)
    main()
