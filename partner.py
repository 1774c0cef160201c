"""A joint task at the bench: the HOAP-3 watches the demonstrator, its MTRNN's evidence feeds the
DNF joint-action fields, and the fields choose which learned intention it enacts (imitate,
complete toward a shared goal, warn of an error, take turns).

    python partner.py                               # task=complete_left_u, outputs/latest
    python partner.py task=error_left               # warns, the partner stops, robot does UL
    python partner.py task=novelty_rl checkpoint=tests/data/regression   # the first model
    python -m selector.report                       # every task against the logic

Tasks are conf/task/*.yaml; the architecture is conf/dnf/selector.yaml, expanded for the
model's intentions. Writes outputs/<date>/<time>_partner_<task>/ (timeline.json, summary.json,
the fields' PNG, tb/, an mp4 where OpenGL is available).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from runio.cli import guarded
from runio.overrides import check_overrides
from selector.app import PartnerApp, run_app, validate

ConfigStore.instance().store(name="partner_schema", node=PartnerApp)


@hydra.main(version_base=None, config_path="conf", config_name="partner")
def main(cfg: DictConfig) -> None:
    app: PartnerApp = OmegaConf.to_object(cfg)
    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    # task, checkpoint, architecture or config problems: one line, exit 2 (runio.cli)
    guarded("partner.py", lambda: run_app(app, run_dir, log=logging.getLogger("run").info),
            run_dir, run_dir / f"{hc.job.name}.log")


if __name__ == "__main__":
    check_overrides(sys.argv[1:], "partner", "partner.py", groups=("task",), validate=validate)
    main()
