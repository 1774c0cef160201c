"""One job = the whole pipeline for one setting: the first training (the run `train.py` makes),
then the imitation of the demonstrator's RL continued from it (Arie et al. 2011 Sec 3.2.2, as
`experiment=imitate_rl`), then planning for a goal and executing the plans (Sec 3.2.3, as
`plan.py`). `python train.py experiment=pipeline` turns it on; a sweep runs one pipeline per job:

    python train.py -m experiment=pipeline model.seed=0,1,2,3,4,5,6,7

The stages' runs lie inside the job's run folder (`imitated/`, `plan/`), and the job's
`summary.json` gets a `pipeline` section with every headline figure (`headline`), the table
row `python -m apps.report <multirun dir>` reads.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path


@dataclass
class PipelineConfig:
    enabled: bool = False
    # the imitation stage (the values of conf/experiment/imitate_rl.yaml); empty: skipped
    imitate: list[str] = field(default_factory=lambda: ["RL"])
    imitate_epochs: int = 750       # at the optimizer's `optim.continue_lr`
    # folders of sequences the imitation adds to the first training's (`data.extra`)
    imitate_extra: list[str] = field(default_factory=lambda: ["demos_setdown"])
    # rounds of practice after the imitation (`practice.rounds`, mtrnn.practice)
    imitate_practice: int = 4
    goal: str = "left"          # conf/goal/<goal>.yaml; empty: no planning stage

    def validate(self) -> list[str]:
        from robots.outcome import ACTIONS
        from selector.intentions import GOALS

        p = []
        bad = [a for a in self.imitate if a not in ACTIONS]
        if bad:
            p.append(f"pipeline.imitate has unknown actions {bad}; known: {', '.join(ACTIONS)}")
        if self.imitate_epochs < 1:
            p.append(f"pipeline.imitate_epochs must be >= 1, got {self.imitate_epochs}")
        if not 0 <= self.imitate_practice <= 100:
            p.append(f"pipeline.imitate_practice must be in 0..100, got "
                     f"{self.imitate_practice}")
        known = sorted(g.stem for g in GOALS.glob("*.yaml"))
        if self.goal and self.goal not in known:
            p.append(f"pipeline.goal: unknown goal {self.goal!r}; goals: {', '.join(known)}")
        return p


def continue_pipeline(cfg, run_dir: Path, first: dict, train, log=print) -> dict:
    """The stages after the first training (whose run is `run_dir`, its summary `first`; `train`
    is `apps.train.run`, passed in by it): returns the `pipeline` section of the job's
    summary."""
    from apps.plan import PlanApp
    from apps.plan import run as plan
    from selector.intentions import load_goal

    p = cfg.pipeline
    out = {"first": str(run_dir), "stages": {"train": first["wall_s"]}}
    second = None
    if p.imitate:
        t0 = time.perf_counter()
        icfg = replace(cfg, name=f"{cfg.name}_imitate", resume=False, resume_dir=None,
                       init_from=str(run_dir),
                       data=replace(cfg.data, actions=sorted(set(cfg.data.actions) |
                                                             set(p.imitate)),
                                    observe_only=sorted(set(cfg.data.observe_only) |
                                                        set(p.imitate)),
                                    extra=list(dict.fromkeys([*cfg.data.extra,
                                                              *p.imitate_extra]))),
                       loop=replace(cfg.loop, epochs=p.imitate_epochs),
                       optim=replace(cfg.optim, lr=cfg.optim.continue_lr),
                       practice=replace(cfg.practice, rounds=p.imitate_practice),
                       corrective=replace(cfg.corrective, rounds=0),
                       pipeline=replace(p, enabled=False))
        log(f"pipeline: imitating {', '.join(p.imitate)} from the demonstrator")
        second = train(icfg, run_dir / "imitated", log=log)
        out["imitated"] = str(run_dir / "imitated")
        out["stages"]["imitate"] = time.perf_counter() - t0
    planned = None
    if p.goal:
        t0 = time.perf_counter()
        pcfg = PlanApp(checkpoint=str(run_dir / ("imitated" if second else "")),
                       goal=load_goal(p.goal), model=cfg.model, threads=cfg.threads,
                       feedback=list(cfg.eval.feedback), lead=cfg.eval.lead,
                       decode=cfg.eval.decode, backend=cfg.backend, device=cfg.device)
        log(f"pipeline: planning for goal {p.goal}")
        planned = plan(pcfg, run_dir / "plan", log=log)
        out["plan"] = str(run_dir / "plan")
        out["stages"]["plan"] = time.perf_counter() - t0
    out["headline"] = headline(first, second, planned, p)
    return out


def headline(first: dict, second: dict | None, planned: dict | None, p: PipelineConfig,
             ) -> dict:
    """The figures a sweep compares, flat (name -> number): MSE, executed successes per action
    (as shares), the imitated actions, plans found and reached, IIS share, recognition, X share
    of the IS map, wall times."""
    h = {"mse": first["mse"], "is_map_x": first["is_map"]["share"].get("X", 0.0),
         "train_wall_s": first["wall_s"]}
    for a, r in first.get("execution", {}).items():
        h[f"executed_{a}"] = r["ok"] / r["runs"]
    if "execution" in first:
        h["executed_trained"] = (sum(r["ok"] for r in first["execution"].values())
                                 / sum(r["runs"] for r in first["execution"].values()))
    if "recognition" in first:
        h["recognition_first"] = first["recognition"]["accuracy"]
    if second is not None:
        h["mse_imitated"] = second["mse"]
        h["imitate_wall_s"] = second["wall_s"]
        if second.get("practice"):
            h["practice_wall_s"] = second["practice"]["wall_s"]
        h["is_map_x_imitated"] = second["is_map"]["share"].get("X", 0.0)
        for a in p.imitate:
            r = second.get("execution", {}).get(a)
            if r:
                h[f"imitated_{a}"] = r["ok"] / r["runs"]
        if "recognition" in second:
            h["recognition_imitated"] = second["recognition"]["accuracy"]
    if planned is not None:
        plans = planned["plans"]
        h["plans_found"] = len(plans)
        h["plans_reached"] = sum(bool(q.get("executed_outcome_ok")) for q in plans)
        for q in plans:
            h[f"plan_{q['label']}_reached"] = float(bool(q.get("executed_outcome_ok")))
        if "iis_map" in planned:
            sh = planned["iis_map"]["share"]
            h["iis_reached"] = 1.0 - sh.get("-", 0.0)
        h["plan_wall_s"] = planned["wall_s"]
    return h
