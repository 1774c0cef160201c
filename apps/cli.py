"""The toolkit's commands. `python train.py` (and plan.py, joint.py, partner.py in the
repository root) and the console scripts `hoap3-train`, `hoap3-plan`, `hoap3-joint`,
`hoap3-partner` (pyproject.toml) all run `main(name)`: the command line is checked first, one
line and exit 2 for a misspelt key, a bad value or an unknown group option, before Hydra makes
a run folder (`runio.overrides`); then Hydra composes `conf/<name>.yaml` with the app's
dataclass schema and the app's `run` goes in `runio.cli.guarded` (a user-facing error is one
line, exit 2, and an empty run folder is removed). The configs are the repository's `conf/`,
so the console scripts are for a checkout installed with `pip install -e .`.
"""

from __future__ import annotations

import importlib
import logging
import os
import shutil
import sys
import tempfile
from pathlib import Path

CONF = Path(__file__).resolve().parent.parent / "conf"
#: command -> (app module, schema class, run function, config groups whose options are checked,
#: whether run takes the outputs folder that `outputs/latest` lives in)
COMMANDS = {
    "train": ("apps.train", "TrainApp", "run", (), True),
    "plan": ("apps.plan", "PlanApp", "run", ("goal",), False),
    "joint": ("apps.joint", "JointApp", "run_app", ("scenario",), False),
    "partner": ("apps.partner", "PartnerApp", "run_app", ("task",), False),
}


def main(name: str) -> None:
    if name == "train":
        # Before torch loads: its idle OpenMP thread would spin ~8 ms after each parallel op
        # on the core the training pass's second lane needs; a short spin instead. The other
        # commands' small ops are faster with the default (mtrnn/threads.py).
        os.environ.setdefault("GOMP_SPINCOUNT", "3000")
    import hydra
    from hydra.core.config_store import ConfigStore
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import OmegaConf

    from runio.cli import guarded
    from runio.overrides import check_overrides

    module, schema, run_name, groups, takes_outputs = COMMANDS[name]
    app_module = importlib.import_module(module)
    ConfigStore.instance().store(name=f"{name}_schema", node=getattr(app_module, schema))
    prog = Path(sys.argv[0]).name or f"{name}.py"
    check_overrides(sys.argv[1:], name, prog, groups=groups, validate=app_module.validate)
    run = getattr(app_module, run_name)
    scratch = _scratch_run_dir() if name == "train" else None

    @hydra.main(version_base=None, config_path=str(CONF), config_name=name)
    def task(cfg) -> None:
        app = OmegaConf.to_object(cfg)
        hc = HydraConfig.get()
        run_dir = Path(hc.runtime.output_dir)
        kw = {"outputs": Path(hydra.utils.get_original_cwd()) / "outputs"} if takes_outputs \
            else {}
        summary = guarded(prog, lambda: run(app, run_dir, log=logging.getLogger("run").info,
                                            **kw), run_dir, run_dir / f"{hc.job.name}.log")
        if getattr(app, "objective", ""):       # what a sweeper such as Optuna optimises
            return guarded(prog, lambda: objective(summary, app.objective))
        return None

    try:
        task()
    finally:
        if scratch:
            shutil.rmtree(scratch, ignore_errors=True)


def _scratch_run_dir() -> str | None:
    """For a torchrun rank other than 0 (`mtrnn.distributed`: rank 0 alone writes), Hydra's
    run folder and its .hydra/ go to a temporary folder removed at the end, so the ranks do
    not make one run folder each."""
    from mtrnn.distributed import launched

    ranks = launched()
    if ranks is None or ranks.writes:
        return None
    scratch = tempfile.mkdtemp(prefix=f"hoap3-train-rank{ranks.rank}-")
    sys.argv += [f"hydra.run.dir={scratch}", "hydra.output_subdir=null"]
    return scratch


def objective(summary: dict, path: str) -> float:
    """The figure at dotted `path` of a run's summary, as a float (one clear error otherwise)."""
    v = summary
    for i, k in enumerate(path.split(".")):
        if not isinstance(v, dict) or k not in v:
            known = ", ".join(sorted(k2 for k2, x in v.items() if isinstance(x, int | float | dict)
                                     and not isinstance(x, bool))) if isinstance(v, dict) else ""
            where = ".".join(path.split(".")[:i]) or "summary.json"
            raise ValueError(f"objective {path!r}: {where} has no {k!r}"
                             + (f" (it has {known})" if known else ""))
        v = v[k]
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ValueError(f"objective {path!r} is not a number in summary.json (got {v!r})")
    return float(v)


def train() -> None:
    main("train")


def plan() -> None:
    main("plan")


def joint() -> None:
    main("joint")


def partner() -> None:
    main("partner")
