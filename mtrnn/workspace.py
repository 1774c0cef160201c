"""Regeneration across the workspace: every action executed with the block beyond where it was
taught, the scripted teacher's own success beside it.

Arie et al. (2011) Sec 3.2.1 taught and tested with the block at -2, 0 and +2 cm and report 100 %
regeneration there. This table moves the block over -3..+3 cm in 0.5 cm steps (`OFFSETS`),
`trials` seeded noisy trials each (`mtrnn.execute.success_table`, the same acting rule and
noise as the training's evaluation), so a model's reach beyond its teaching shows next to what
the teacher itself achieves at each offset (`teacher_table`, the same noise and trial seeds):

    python -m mtrnn.workspace --checkpoint outputs/latest
    python -m mtrnn.workspace --checkpoint multirun/<date>/<time>_pipeline   # every job

A pipeline job (`experiment=pipeline`) is read at its final model, the imitated one in
`<job>/imitated/` (all four actions: the trained ones and the imitated RL).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mtrnn.execute import DECODE, FEEDBACK, LEAD, NOISE, success_table, trial_seed
from mtrnn.threads import fork_map

#: -3..+3 cm in 0.5 cm steps: the taught offsets (-2, 0, +2) and beyond.
OFFSETS = tuple(float(x) for x in np.arange(-3.0, 3.01, 0.5))


def by_offset(table: dict[str, dict], offsets, trials: int) -> dict[str, list[int]]:
    """`success_table`'s labels (ordered offset by offset, trial by trial) as successes per
    offset: {action: [ok at offsets[0], ...]}."""
    out = {}
    for a, r in table.items():
        labs = r["labels"]
        out[a] = [sum(lab == a for lab in labs[i * trials:(i + 1) * trials])
                  for i in range(len(offsets))]
    return out


def teacher_table(actions, offsets=OFFSETS, trials: int = 3, noise: float = NOISE,
                  seed: int = 0, workers: int | None = None) -> dict[str, list[int]]:
    """The scripted teacher's successes per offset, {action: [ok at offsets[0], ...]}, with the
    executions' sensor and actuator noise and trial seeds (`mtrnn.execute.trial_seed`)."""
    jobs = [(a, off, trial_seed(seed, k, off), noise) for a in actions for off in offsets
            for k in range(trials)]
    it = iter(fork_map(_teach, jobs, workers))
    return {a: [sum(next(it) for _ in range(trials)) for _ in offsets] for a in actions}


_TEACHER: dict = {}


def _teach(job) -> bool:
    from robots.env import EnvConfig, Hoap3Env
    from robots.outcome import judge
    from robots.teacher import Teacher

    a, off, seed, noise = job
    if _TEACHER.get("noise") != noise:       # one world per process
        _TEACHER.update(noise=noise, teacher=Teacher(Hoap3Env(EnvConfig(
            obs_noise=noise, act_noise=noise))))
    ep = _TEACHER["teacher"].run(a, offset_cm=off, seed=seed)
    return judge(ep.arrays()["block"]).ok(a)


def model_table(brain, actions=None, offsets=OFFSETS, trials: int = 3, noise: float = NOISE,
                seed: int = 0, feedback=FEEDBACK, lead: float = LEAD, decode: str = DECODE,
                workers: int | None = None) -> dict[str, list[int]]:
    """A trained brain's successes per offset, {action: [ok at offsets[0], ...]}."""
    actions = list(actions or brain.actions)
    table = success_table(brain, actions, tuple(offsets), trials, noise, seed, feedback, lead,
                          workers, decode)
    return by_offset(table, offsets, trials)


def final_run(path: Path) -> Path:
    """The model a path stands for: a pipeline job's imitated run where it has one."""
    return path / "imitated" if (path / "imitated" / "checkpoint.json").exists() else path


def runs_of(path: Path) -> list[Path]:
    """A run, or every job of a sweep folder (numbered folders with a checkpoint)."""
    if not path.is_dir():
        raise ValueError(f"{path}: no such folder (a run or a sweep folder)")
    if (path / "checkpoint.json").exists():
        return [final_run(path)]
    jobs = sorted((d for d in path.iterdir() if d.is_dir() and d.name.isdigit()
                   and (d / "checkpoint.json").exists()), key=lambda d: int(d.name))
    if not jobs:
        raise ValueError(f"{path}: neither a run (checkpoint.json) nor a sweep folder (numbered "
                         "job folders with checkpoint.json)")
    return [final_run(j) for j in jobs]


def format_tables(teacher: dict[str, list[int]], models: dict[str, dict[str, list[int]]],
                  offsets, trials: int) -> str:
    """One row per offset: the teacher's successes, then each model's, per action."""
    actions = list(teacher)
    names = list(models)
    head = f"{'offset':>6s}  {'teacher':^{3 * len(actions)}s}" + "".join(
        f"  {n:^{3 * len(actions)}s}" for n in names)
    sub = f"{'cm':>6s}  " + "  ".join(" ".join(f"{a:>2s}" for a in actions)
                                     for _ in range(1 + len(names)))
    rows = [head, sub]
    for i, off in enumerate(offsets):
        cells = [" ".join(f"{teacher[a][i]:>2d}" for a in actions)]
        for n in names:
            cells.append(" ".join(f"{models[n][a][i]:>2d}" if a in models[n] else " -"
                                  for a in actions))
        rows.append(f"{off:>+6.1f}  " + "  ".join(cells))
    n_all = trials * len(offsets)

    def share(t):
        return " ".join((" -" if a not in t else "**" if sum(t[a]) == n_all else
                         f"{round(100 * sum(t[a]) / n_all):>2d}") for a in actions)
    rows.append(f"{'%':>6s}  " + "  ".join(share(t) for t in [teacher, *models.values()]))
    rows.append(f"(successes of {trials} per offset; % of {n_all} per action, ** = 100 %)")
    return "\n".join(rows)


def summary(teacher, models, offsets, trials) -> dict:
    n_all = trials * len(offsets)
    share = {n: {a: sum(v) / n_all for a, v in t.items()} for n, t in models.items()}
    return {"offsets_cm": list(offsets), "trials": trials, "teacher": teacher, "models": models,
            "share": share, "worst_share": {n: min(t.values()) for n, t in share.items()}}


def main(argv: list[str] | None = None) -> None:
    """python -m mtrnn.workspace --checkpoint RUN|SWEEP [...]: every action at -3..+3 cm."""
    from robots.env import OFFSET_CM
    from runio.cli import Parser, between, count, guarded, nonnegative

    ap = Parser(prog="python -m mtrnn.workspace", description=main.__doc__)
    ap.add_argument("--checkpoint", nargs="+", default=["outputs/latest"],
                    help="runs or sweep folders (a pipeline job: its imitated model)")
    ap.add_argument("--offsets", nargs="+", type=between(*OFFSET_CM), default=list(OFFSETS),
                    help="block offsets (cm; default -3..+3 in 0.5 steps)")
    ap.add_argument("--trials", type=count(1), default=3)
    ap.add_argument("--noise", type=nonnegative, default=NOISE)
    ap.add_argument("--seed", type=count(0), default=0)
    ap.add_argument("--json", metavar="PATH", help="also write the figures to this JSON file")
    a = ap.parse_args(argv)
    guarded(ap.prog, lambda: _main(a))


def _main(a) -> None:
    from mtrnn.brain import Brain
    from robots.outcome import ACTIONS
    from runio.atomic import write_json

    if a.json and not Path(a.json).parent.is_dir():     # before the minutes of acting
        raise ValueError(f"--json: {Path(a.json).parent} is not a folder")
    runs = [r for c in a.checkpoint for r in runs_of(Path(c))]
    brains = {str(r): Brain.from_run(r) for r in runs}      # every checkpoint checked first
    offsets = tuple(a.offsets)
    actions = [x for x in ACTIONS if any(x in b.actions for b in brains.values())]
    teacher = teacher_table(actions, offsets, a.trials, a.noise, a.seed)
    models = {}
    for i, (name, brain) in enumerate(brains.items()):
        models[name] = model_table(brain, None, offsets, a.trials, a.noise, a.seed)
        print(f"model {i}: {name}", flush=True)
    short = {f"m{i}": t for i, t in enumerate(models.values())}
    print(format_tables(teacher, short, offsets, a.trials))
    s = summary(teacher, models, offsets, a.trials)
    for i, (name, w) in enumerate(s["worst_share"].items()):
        print(f"m{i}: worst action {100 * w:.0f} %  {name}")
    if a.json:
        write_json(Path(a.json), s)
        print(f"wrote {a.json}")


if __name__ == "__main__":
    main()
