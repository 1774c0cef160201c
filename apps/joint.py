"""The run behind `joint.py` (Erlhagen 2014 Sec 5, Silva 2016 Sec 5): one scenario through the
joint-action architecture with the robot in the loop.

Prints the decision timeline (time, winning AEHA population, the robot's face, the inferred
emotion, the speech line) and whether each result the paper reports was reproduced; writes
timeline.json, summary.json, space-time PNGs of the scenario's fields (like Erlhagen 2014 Fig
3, 5, 7, 8 and Silva 2016 Fig 8, 9, 12, 13) and the same figures and the timeline to TensorBoard.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from dnf.config import ArchitectureError, load
from joint.robot import RobotConfig
from joint.scenario import ROOT, ScenarioConfig, budget_problems, run
from runio.atomic import write_json
from runio.checks import nonfinite


@dataclass
class JointApp:
    name: str = "joint"
    scenario: ScenarioConfig = field(default_factory=ScenarioConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    architecture: str = "conf/dnf/joint_action.yaml"
    dt_s: float = 0.05          # seconds of scenario per Euler step of the fields
    seed: int = 0
    figures: bool = True
    tensorboard: bool = True


def table(timeline: dict) -> list[str]:
    rows = [f"{'t (s)':>7}  {'action':<17} {'face':<10} {'emotion':<10} speech"]
    for d in timeline["decisions"]:
        rows.append(f"{d['t']:7.2f}  {d['action']:<17} {str(d['expression']):<10} "
                    f"{str(d['emotion']):<10} {d['speech']}")
    return rows


def architecture(cfg: JointApp):
    path = Path(cfg.architecture)
    return load(path if path.is_absolute() else ROOT / path)


def validate(cfg: JointApp) -> list[str]:
    """Every problem of a joint-action run's config, the architecture's and the scenario's
    included, each naming its key (checked before Hydra makes a run directory)."""
    problems = nonfinite(cfg)
    if problems:
        return problems
    try:
        arch = architecture(cfg)
    except ArchitectureError as e:
        return [f"architecture {cfg.architecture!r}: {e}"]
    problems = cfg.scenario.validate(arch) + cfg.robot.validate()
    if cfg.seed < 0:
        problems.append(f"seed must be >= 0, got {cfg.seed}")
    return problems + budget_problems(cfg.scenario.end_s, cfg.dt_s, arch)


def run_app(cfg: JointApp, run_dir: Path, log=print) -> dict:
    problems = validate(cfg)
    if problems:
        raise ValueError("; ".join(problems))
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    arch = architecture(cfg)
    timeline, hist = run(cfg.scenario, cfg.robot, arch, dt_s=cfg.dt_s, seed=cfg.seed)
    sc = cfg.scenario
    log(f"scenario {sc.name} ({sc.paper}): {timeline['end_s']:.1f} s simulated in "
        f"{timeline['wall_s']:.2f} s")
    for r in table(timeline):
        log("  " + r)
    for e in timeline["errors"]:
        log(f"  error detected at {e['t']:.2f} s: {e['kind']} ({e['what']})")
    if sc.done_when:
        log(f"  {sc.done_when} section {'built' if timeline['complete'] else 'NOT built'}"
            + (f" at {timeline['task_time_s']:.1f} s" if timeline["task_time_s"] else "")
            + (f"; out of order: {timeline['order_violations']}"
               if timeline["order_violations"] else ""))
    rep = timeline["reproduced"]
    if rep:
        log("  paper's result reproduced: " + ", ".join(
            f"{k} {'yes' if v else 'NO'}" for k, v in rep.items()))
    write_json(run_dir / "timeline.json", timeline)
    summary = {"scenario": sc.name, "paper": sc.paper, "reproduced": rep,
               "all_reproduced": all(rep.values()) if rep else None,
               "decisions": [d["action"] for d in timeline["decisions"]],
               "task_time_s": timeline["task_time_s"], "complete": timeline["complete"],
               "simulated_s": timeline["end_s"], "wall_s": timeline["wall_s"]}
    if cfg.figures or cfg.tensorboard:
        from dnf.figures import spacetime

        marks = [(d["t"], d["action"]) for d in timeline["decisions"]]
        fig = spacetime(hist, arch, sc.figures, title=f"{sc.name} ({sc.paper})",
                        dt_s=cfg.dt_s, marks=marks)
        if cfg.figures:
            fig.savefig(run_dir / f"{sc.name}_fields.png", dpi=100)
            summary["figure"] = f"{sc.name}_fields.png"
        if cfg.tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            with SummaryWriter(str(run_dir / "tb")) as tb:
                tb.add_figure(f"fields/{sc.name}", fig)
                tb.add_text("timeline", "\n".join("    " + r for r in table(timeline)))
                for name in sc.figures:   # activity of each decision population over time
                    peak = hist[name].max(axis=1)
                    for k in range(0, len(peak), 10):
                        tb.add_scalar(f"max_u/{name}", float(peak[k]),
                                      global_step=k)
                if timeline["task_time_s"] is not None:
                    tb.add_scalar("task_time_s", timeline["task_time_s"])
        import matplotlib.pyplot as plt
        plt.close(fig)
    write_json(run_dir / "summary.json", summary)
    return summary
