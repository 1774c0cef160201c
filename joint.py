"""Run a joint-action scenario: the robot infers its partner's goal and emotion and picks a
complementary action (Erlhagen & Bicho, Erlhagen 2014 and Silva 2016).

    python joint.py                               # s51_anticipation (Erlhagen 2014 Sec 5.1)
    python joint.py scenario=exp1_2               # Silva 2016 Experiment 1-2
    python joint.py -m scenario=exp4_fear,exp4_neutral,exp4_happy
    python -m joint.report                        # every scenario against the papers

Scenarios are conf/scenario/*.yaml; the architecture is conf/dnf/joint_action.yaml. Writes
outputs/<date>/<time>_joint_<scenario>/ (timeline.json, summary.json, PNG, tb/).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from joint.app import JointApp, run_app, validate
from runio.cli import guarded
from runio.overrides import check_overrides

ConfigStore.instance().store(name="joint_schema", node=JointApp)


@hydra.main(version_base=None, config_path="conf", config_name="joint")
def main(cfg: DictConfig) -> None:
    app: JointApp = OmegaConf.to_object(cfg)
    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    # scenario, architecture or config problems: one line, exit 2 (runio.cli)
    guarded("joint.py", lambda: run_app(app, run_dir, log=logging.getLogger("run").info),
            run_dir, run_dir / f"{hc.job.name}.log")


if __name__ == "__main__":
    check_overrides(sys.argv[1:], "joint", "joint.py", groups=("scenario",), validate=validate)
    main()
