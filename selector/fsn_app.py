"""NARLE's functional systems network on the HOAP-3 (Sandamirskaya et al., Fig 6), the episodes
of `conf/fsn/hoap3.yaml` with a trained model's intentions as the behaviours.

    python -m selector.fsn_app                                  # outputs/latest, goal left
    python -m selector.fsn_app --checkpoint tests/data/imitation --seed 1 --out DIR

Each episode starts at home with the scene put back. In the shipped episodes the FSN first
learns an intention that reaches the goal. Then a perturbation knocks over a block lifted
higher than 3 cm: the learned FS times out and an alternative is learned. Both are then reused,
without learning, with the perturbation off and on.

Writes into `--out`: summary.json (per episode: reached, the FSs used, learned, timed out,
discarded, every attempt with its outcome, the knocks; the FSs kept), fsn_hoap3.png (the
space-time of every FS's action neuron over the episodes, with each episode and timeout
marked) and tb/ (the figure, per-episode scalars).
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from dnf.fsn import FSN, FSNConfig
from dnf.functional_system import FSConfig
from runio.atomic import write_json
from runio.checks import build, read_yaml
from runio.cli import Parser
from selector.fsn_task import Hoap3Task, KnockConfig

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "conf" / "fsn" / "hoap3.yaml"


@dataclass
class EpisodeConfig:
    name: str = ""
    knock: bool = False          # the perturbation in force during this episode
    learn: bool = True           # tentative FSs allowed (False: only the learned ones run)


@dataclass
class FSNAppConfig:
    goal: str = "left"
    fs: FSConfig = field(default_factory=FSConfig)
    max_steps_per_tau: int = 20
    knock: KnockConfig = field(default_factory=KnockConfig)
    episodes: list[EpisodeConfig] = field(default_factory=list)

    def validate(self, where: str) -> list[str]:
        p = self.fs.validate(f"{where}: fs")
        if self.max_steps_per_tau < 1:
            p.append(f"{where}: max_steps_per_tau must be >= 1, got {self.max_steps_per_tau}")
        if not self.knock.above_cm > 0:
            p.append(f"{where}: knock.above_cm must be > 0, got {self.knock.above_cm}")
        if not self.episodes:
            p.append(f"{where}: episodes: at least one")
        return p


def load_config(path: str | Path) -> FSNAppConfig:
    raw = read_yaml(path)
    problems: list[str] = []
    cfg = build(FSNAppConfig, raw, str(path), problems)
    problems += cfg.validate(str(path))
    if problems:
        raise ValueError("; ".join(problems))
    return cfg


def run(cfg: FSNAppConfig, brain, seed: int = 1) -> tuple[list[dict], FSN, list]:
    """The episodes in order with one FSN (what it learns carries over); returns a record per
    episode, the FSN, and the episodes' traces shifted onto one step axis."""
    task = Hoap3Task(brain, cfg.goal, seed=seed)
    fs = FSConfig(**{**asdict(cfg.fs), "tau": task.tau})
    fsn = FSN(FSNConfig(fs=fs, seed=seed, max_steps=cfg.max_steps_per_tau * task.tau),
              task.actions, goal=cfg.goal)
    records, trace, offset = [], [], 0
    for e in cfg.episodes:
        task.knock = cfg.knock if e.knock else None
        n_att, n_knock = len(task.attempts), task.knocks
        ep = fsn.run(task, learn=e.learn)
        records.append({
            "name": e.name, "knock": e.knock, "learn": e.learn, "reached": ep.reached,
            "steps": ep.steps, "used": [list(u) for u in ep.used],
            "learned": [list(u) for u in ep.learned], "timed_out": [list(u) for u in ep.failures],
            "discarded": ep.discarded,
            "attempts": [{"action": a, "outcome": o} for a, _, o in task.attempts[n_att:]],
            "knocks": task.knocks - n_knock, "start_step": offset})
        trace += [(offset + k, lab, up, ua, ug) for k, lab, up, ua, ug in ep.trace]
        offset += ep.steps + 1
    return records, fsn, trace


def figure(trace: list, records: list[dict], title: str):
    """Each FS's action neuron U_a over the episodes' steps (a row per FS, tentative ones by
    their action), episodes marked, and a red x where a run ended without its goal neuron (a
    learned FS timed out, a tentative one was discarded)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(dict.fromkeys(lab for _, lab, *_ in trace))
    T = max(k for k, *_ in trace) + 1
    img = np.zeros((len(rows), T))
    for k, lab, _, ua, _ in trace:
        img[rows.index(lab), k] = ua
    fig, ax = plt.subplots(figsize=(11, 0.45 * len(rows) + 1.8), constrained_layout=True)
    ax.imshow(img, aspect="auto", cmap="Greys", vmin=0, vmax=1, interpolation="nearest")
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(rows, fontsize=8)
    ax.set_xlabel("FSN step (one control step of the robot)")
    for r in records:
        ax.axvline(r["start_step"] - 0.5, color="tab:blue", lw=1)
        ax.text(r["start_step"] + 2, -0.7, f"{r['name']}{' (knock)' if r['knock'] else ''}",
                fontsize=7, color="tab:blue", va="bottom")
    starts = {r["start_step"] for r in records}
    runs: list[list] = []                          # one FS's consecutive steps in an episode
    for k, lab, _, _, ug in trace:
        if runs and runs[-1][0] == lab and runs[-1][2] == k - 1 and k not in starts:
            runs[-1][2], runs[-1][3] = k, runs[-1][3] or ug > 0
        else:
            runs.append([lab, k, k, ug > 0])
    for lab, _, end, goal in runs:                 # no goal neuron: timed out, or discarded
        if not goal:
            ax.plot(end, rows.index(lab), "x", color="tab:red", ms=8, mew=2)
    fig.suptitle(title, fontsize=9)
    return fig


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m selector.fsn_app", description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoint", default="outputs/latest",
                    help="a trained run (default outputs/latest)")
    ap.add_argument("--config", default=str(CONFIG), help="the episodes (YAML)")
    ap.add_argument("--seed", type=int, default=1, help="the FSN's and the noise's seed")
    ap.add_argument("--out", default="outputs/fsn_hoap3", help="output folder")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
    except ValueError as e:
        ap.error(str(e))
    from mtrnn.brain import Brain
    from mtrnn.checkpoint import CheckpointError

    try:
        brain = Brain.from_run(args.checkpoint)
    except (CheckpointError, OSError, ValueError) as e:
        ap.error(f"--checkpoint {args.checkpoint}: {e}".splitlines()[0])
    t0 = time.perf_counter()
    try:
        records, fsn, trace = run(cfg, brain, seed=args.seed)
    except ValueError as e:               # e.g. an unknown goal
        ap.error(str(e))
    for r in records:
        print(f"{r['name']:<14} knock {'on ' if r['knock'] else 'off'} "
              f"learn {'on ' if r['learn'] else 'off'}: "
              f"{'reached' if r['reached'] else 'NOT reached'} {cfg.goal} in {r['steps']} steps; "
              f"attempts {' '.join(a['action'] + '->' + a['outcome'] for a in r['attempts'])}"
              + (f"; learned {[u[1] for u in r['learned']]}" if r["learned"] else "")
              + (f"; timed out {[u[1] for u in r['timed_out']]}" if r["timed_out"] else ""))
    kept = [[f.problem, f.action, f.goal] for f in fsn.learned]
    print(f"FSs kept: {', '.join(f'{p}-{a}->{g}' for p, a, g in kept)}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import matplotlib.pyplot as plt

    fig = figure(trace, records, f"FSN on the HOAP-3, goal {cfg.goal} "
                                 f"({args.checkpoint}, seed {args.seed})")
    fig.savefig(out / "fsn_hoap3.png", dpi=90)
    from torch.utils.tensorboard import SummaryWriter

    with SummaryWriter(str(out / "tb")) as tb:
        tb.add_figure("fsn", fig)
        for i, r in enumerate(records):
            tb.add_scalar("episode/reached", float(r["reached"]), i)
            tb.add_scalar("episode/steps", r["steps"], i)
            tb.add_scalar("episode/timed_out", len(r["timed_out"]), i)
            tb.add_scalar("fss_kept", len(kept), i)
    plt.close(fig)
    summary = {"checkpoint": str(args.checkpoint), "config": str(args.config),
               "seed": args.seed, "goal": cfg.goal, "episodes": records, "kept": kept,
               "all_reached": all(r["reached"] for r in records),
               "wall_s": round(time.perf_counter() - t0, 2),
               "files": ["fsn_hoap3.png", "tb/"]}
    write_json(out / "summary.json", summary)
    print(f"wrote {out}/ (summary.json, fsn_hoap3.png, tb/) in {summary['wall_s']:.1f} s")
    return 0 if summary["all_reached"] else 1


if __name__ == "__main__":
    sys.exit(main())
