"""The planning run behind `plan.py` (Arie et al. 2011 Sec 3.2.3, Fig 15-17).

Loads a trained brain, turns the goal into a sensory state with the simulator, searches the
initial state from many starts at once (`mtrnn.planner`), prints the distinct plans, executes
each in MuJoCo and judges it by the goal's success check; the IIS map repeats the search from
an 11 x 11 grid of starts. Writes summary.json and TensorBoard figures into the run directory.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from mtrnn.backends import backend_problems, device_problems, resolve
from mtrnn.brain import Brain
from mtrnn.checkpoint import json_path
from mtrnn.execute import DECODE, FEEDBACK, LEAD, decode_problems, execute, feedback_problems
from mtrnn.figures import log_figure
from mtrnn.model import MTRNNConfig
from mtrnn.planner import PlannerConfig, goal_distance, goal_of, grid_starts, search
from robots.env import OFFSET_CM, placement_problems
from robots.goal import GoalConfig, goal_observation, reached
from runio.atomic import write_json
from runio.checks import is_int, nonfinite
from runio.process import flush_denormals


@dataclass
class IISConfig:
    enabled: bool = True
    n: int = 11


@dataclass
class PlanApp:
    name: str = "plan"
    checkpoint: str = "outputs/latest"
    goal: GoalConfig = field(default_factory=GoalConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    model: MTRNNConfig = field(default_factory=MTRNNConfig)   # the size the checkpoint must have
    iis: IISConfig = field(default_factory=IISConfig)
    execute: bool = True
    offset_cm: float = 0.0
    # how plans are acted out (as train.py's eval.feedback / eval.lead / eval.decode; see
    # mtrnn.execute)
    feedback: list[float] = field(default_factory=lambda: list(FEEDBACK))
    lead: float = LEAD
    decode: str = DECODE
    threads: int = 2   # torch threads, fixed for reproducible searches (as train.py's threads)
    # where the search's IS gradients run (mtrnn.backends): auto is numba's hand-written
    # backward on the CPU, torch autograd on any other device
    backend: str = "auto"
    device: str = "cpu"


def validate(cfg: PlanApp) -> list[str]:
    """Every problem of a planning config that can be seen without the checkpoint (checked
    before Hydra makes a run directory, `runio.overrides.check_overrides`, and by `run`)."""
    problems = nonfinite(cfg)
    if problems:
        return problems
    problems = cfg.goal.validate() + cfg.planner.validate()
    problems += [f"model.{p}" for p in cfg.model.validate()]
    problems += feedback_problems("feedback", cfg.feedback)
    problems += decode_problems("decode", cfg.decode)
    problems += placement_problems("offset_cm", [cfg.offset_cm], OFFSET_CM)
    if not 2 <= cfg.iis.n <= 51:
        problems.append(f"iis.n must be in 2..51 (an n x n grid of starts), got {cfg.iis.n}")
    if not 0 <= cfg.lead <= 2:
        problems.append(f"lead must be in [0, 2], got {cfg.lead}")
    if not 1 <= cfg.threads <= 256:
        problems.append(f"threads must be in 1..256, got {cfg.threads}")
    problems += device_problems("device", cfg.device)
    problems += backend_problems("backend", cfg.backend, cfg.device)
    js = json_path(cfg.checkpoint)
    if not js.is_file():
        problems.append(f"checkpoint {cfg.checkpoint!r}: no checkpoint there (train one with "
                        "`python train.py`)")
        return problems
    try:   # the imagery's length, for planner.min_step, without loading the tensors
        horizon = max(json.loads(js.read_text())["lengths"].values())
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return problems          # a malformed checkpoint: Brain.load says what is wrong
    if is_int(horizon):
        problems += [q for q in cfg.planner.validate(horizon) if "min_step" in q]
    return problems


def run(cfg: PlanApp, run_dir: Path, log=print) -> dict:
    problems = validate(cfg)
    if problems:
        raise ValueError("; ".join(problems))
    t0 = time.perf_counter()
    run_dir = Path(run_dir)
    torch.set_num_threads(cfg.threads)
    flush_denormals()
    brain = Brain.from_run(cfg.checkpoint, expect=cfg.model)
    problems = cfg.planner.validate(max(brain.lengths.values()))
    if problems:
        raise ValueError("; ".join(problems))
    obs = goal_observation(cfg.goal)
    goal = goal_of(obs, brain)
    res = search(brain, goal, cfg.planner, backend=cfg.backend, device=cfg.device)
    log(f"goal {cfg.goal.name}: searched {cfg.planner.starts} starts x "
        f"{cfg.planner.iterations} iterations in {res['wall_s']:.1f} s "
        f"(learned actions {brain.actions})")
    plans = res["plans"]
    if not plans:
        log(f"no plan reaches goal {cfg.goal.name!r} within tolerance {cfg.planner.tolerance} "
            f"(closest start: distance {min(res['distance']):.3f}, "
            f"label {res['labels'][int(np.argmin(res['distance']))]})")
    from robots.env import Hoap3Env
    env = Hoap3Env()
    for p in plans:
        line = (f"  plan {p['label']}: IS {np.round(p['is'], 3).tolist()}, distance "
                f"{p['distance']:.3f} at step {p['t_star']} ({p['starts']} of "
                f"{cfg.planner.starts} starts)")
        if cfg.execute:
            ex = execute(brain, torch.tensor(p["is"]), env, cfg.offset_cm,
                         steps=p["t_star"] + 15, feedback=tuple(cfg.feedback), lead=cfg.lead,
                         decode=cfg.decode)
            p["executed_outcome"] = ex.outcome.label
            p["executed_outcome_ok"] = reached(cfg.goal, ex.outcome, ex.block)
            p["final_block_y"] = float(ex.block[-1, 1])
            verdict = "reached" if p["executed_outcome_ok"] else "NOT reached"
            line += (f"; executed: outcome {ex.outcome.label}, block y "
                     f"{ex.block[-1, 1]:+.3f} m -> {verdict}")
        log(line)
    summary = {"goal": cfg.goal.name, "actions": brain.actions, "plans": plans,
               "reached": bool(plans), "search_wall_s": res["wall_s"],
               "tolerance": cfg.planner.tolerance,
               "backend": resolve(cfg.backend, cfg.device), "device": cfg.device,
               "start_labels": res["labels"], "start_distance": res["distance"]}
    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(run_dir / "tb"))
    if cfg.iis.enabled:
        iis = search(brain, goal, cfg.planner, start_activations=grid_starts(cfg.iis.n),
                     backend=cfg.backend, device=cfg.device)
        cells = [lab if ok else "-" for lab, ok in zip(iis["labels"], iis["reached"],
                                                        strict=True)]
        share = {lab: cells.count(lab) / len(cells) for lab in sorted(set(cells))}
        summary["iis_map"] = {"n": cfg.iis.n, "labels": cells, "share": share,
                              "wall_s": iis["wall_s"]}
        log(f"IIS map ({cfg.iis.n}x{cfg.iis.n} starts, {iis['wall_s']:.1f} s): "
            + ", ".join(f"{k} {100 * v:.1f}%" for k, v in share.items()))
        log_figure(writer, "iis_map", iis_figure(cells, cfg.iis.n, cfg.goal.name), run_dir)
    for p in plans:
        log_figure(writer, f"imagery/{p['label']}", plan_figure(brain, p, goal, cfg), run_dir)
    writer.close()
    summary["wall_s"] = time.perf_counter() - t0
    run_dir.mkdir(parents=True, exist_ok=True)
    write_json(run_dir / "summary.json", summary)
    return summary


def iis_figure(cells: list[str], n: int, goal: str):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    from mtrnn.ismap import COLOURS, LABELS
    order = list(LABELS) + ["-"]
    colours = [COLOURS[k] for k in LABELS] + ["#ffffff"]
    idx = np.array([order.index(c) for c in cells]).reshape(n, n)
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.imshow(idx.T, origin="lower", extent=(0, 1, 0, 1), cmap=ListedColormap(colours),
              vmin=0, vmax=len(order) - 1)
    for k, c in enumerate(cells):
        i, j = divmod(k, n)
        ax.text((i + 0.5) / n, (j + 0.5) / n, c, ha="center", va="center", fontsize=7)
    ax.set_xlabel("initial IS unit 1 (activation)")
    ax.set_ylabel("initial IS unit 2 (activation)")
    ax.set_title(f"IIS map, goal {goal}: plan each start converged to ('-': none)", fontsize=9)
    fig.tight_layout()
    return fig


def plan_figure(brain: Brain, plan: dict, goal: dict, cfg: PlanApp):
    """A plan's imagery in self and demonstrator modes (Fig 15-16): right-arm joints, IS
    neurons, distance to the goal, and the imagined final retina beside the goal's."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from robots.pictures import retina_rgb
    fig, axes = plt.subplots(2, 4, figsize=(13, 5.5))
    steps = max(brain.lengths.values())
    for row, (mode, name) in enumerate(((1.0, "self"), (-1.0, "demonstrator"))):
        img = brain.imagine(torch.tensor([plan["is"]]), mode=mode, steps=steps)
        d = goal_distance(brain, torch.as_tensor(img["y_o"]).double(), goal,
                          cfg.planner.weights)[0]
        ax = axes[row]
        ax[0].plot(img["P"][0][:, :4])
        ax[0].set_title(f"{plan['label']} imagery, {name} mode: right arm P", fontsize=9)
        ax[1].plot(img["is_neurons"][0])
        ax[1].set_title("IS neurons", fontsize=9)
        ax[2].plot(d.numpy())
        ax[2].axvline(plan["t_star"], color="k", ls=":")
        ax[2].set_title("distance to goal", fontsize=9)
        t = plan["t_star"]
        ax[3].imshow(np.concatenate([retina_rgb(img["Vv"][0][t]),
                                     np.ones((12, 1, 3)), retina_rgb(goal["Vv"].numpy())], 1))
        ax[3].set_title(f"imagined retina at t*={t} | goal", fontsize=9)
        ax[3].axis("off")
    fig.tight_layout()
    return fig
