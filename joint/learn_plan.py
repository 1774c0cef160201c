"""Learn the toy vehicle's assembly plan from one demonstrated construction with NARLE's Hebbian
rule (Sandamirskaya et al., Eq 2), through `conf/dnf/plan_learning.yaml`.

    python -m joint.learn_plan                          # exp5's construction -> outputs/learn_plan
    python -m joint.learn_plan --scenario exp5 --out DIR
    python -m joint.report --plan outputs/learn_plan/plan.yaml   # the 12 scenarios with it

The demonstration is the construction of a scenario run (default Silva 2016 Experiment 5, the
whole vehicle built by the robot and its partner): the sub-goals as they were achieved, in order
and in time, as the robot's vision of the base reports them. Only that log is used, not the
architecture's plan. For each side of the base the vision shows the newest part there and, for
`cos_s` after each act's condition of satisfaction, the part just added; the newest part is
updated `settle_s` after that (the hand has left the part). Eq 2 pairs each added part with the
newest one where it goes, and the thresholded weights are the plan (`joint.plan`).

Writes into `--out`: plan.yaml, learned.safetensors + learned.json (W of both sides),
summary.json (the learned plan, whether it equals the shipped one, every paired weight and the
largest unpaired one), plan_learning.png (the fields' space-time with the events marked),
plan_weights.png (the learned W between populations) and tb/ (both figures, the weights as
scalars).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import torch

from dnf.architecture import Architecture
from dnf.config import ArchitectureConfig, load
from joint.plan import FIXED, Plan, save
from joint.scenario import ROOT, load_scenario, run
from joint.world import PLACES, SUBGOALS
from runio.atomic import write_json
from runio.cli import Parser
from runio.process import flush_denormals

ARCHITECTURE = ROOT / "conf" / "dnf" / "plan_learning.yaml"
SIDES = ("R", "H")
THRESHOLD = 0.5          # a learned weight above it (of f f ~ 1 when paired) is a prerequisite


class DemonstrationError(ValueError):
    pass


def demonstration(scenario: str = "exp5") -> list[tuple[float, str]]:
    """(time s, sub-goal) of a scenario run's construction; it must be a whole construction
    without undone steps (a demonstration of how to build, not of errors)."""
    cfg = load_scenario(ROOT / "conf" / "scenario" / f"{scenario}.yaml")
    tl, _ = run(cfg, record=False)
    log = tl["achieved"]
    done = {e["subgoal"] for e in log}
    problems = []
    if any(e.get("undone") for e in log):
        problems.append("a step was undone")
    if tl["order_violations"]:
        problems.append(f"out of order: {tl['order_violations']}")
    if not set(SUBGOALS[1:]) <= done | set(cfg.world.achieved):
        problems.append(f"not built: {sorted(set(SUBGOALS[1:]) - done)}")
    if set(cfg.world.achieved) - {"base"}:
        problems.append(f"starts with {sorted(set(cfg.world.achieved) - {'base'})} built")
    if problems:
        raise DemonstrationError(f"scenario {scenario}: not a demonstration of the whole "
                                 f"construction: " + "; ".join(problems))
    return [(e["t"], e["subgoal"]) for e in log]


def vision(events: list[tuple[float, str]], t: float, cos_s: float, settle_s: float
           ) -> dict[str, tuple[str, float]]:
    """The inputs at time t: each side's newest part and the part being added there."""
    want = {}
    for side in SIDES:
        newest = "base"
        for te, sg in events:
            if side not in PLACES[sg]:
                continue
            if t >= te + cos_s + settle_s:
                newest = sg
            if te <= t < te + cos_s:
                want[f"added_{side}"] = (f"ADDED_{side}.{sg}", 1.3)
        want[f"newest_{side}"] = (f"NEWEST_{side}.{newest}", 1.3)
    return want


def learn(events: list[tuple[float, str]], arch_cfg: ArchitectureConfig | None = None,
          dt_s: float = 0.05, cos_s: float = 1.0, settle_s: float = 0.5, tail_s: float = 2.0,
          record: bool = True) -> tuple[Architecture, dict[str, np.ndarray] | None]:
    """The demonstration through the learning architecture, from W = 0."""
    flush_denormals()
    arch = Architecture(arch_cfg or load(ARCHITECTURE), dtype=torch.float64)
    n = int(round((events[-1][0] + cos_s + settle_s + tail_s) / dt_s))
    hist = np.empty((n, arch.N)) if record else None
    for k in range(n):
        arch.apply_inputs(vision(events, k * dt_s, cos_s, settle_s))
        arch.step()
        if record:
            hist[k] = arch.u.numpy()
    history = {name: hist[:, s] for name, s in arch.slices.items()} if record else None
    return arch, history


def pair_weights(arch: Architecture) -> dict[str, np.ndarray]:
    """Each side's learned W between populations (rows NEWEST, columns ADDED), read at their
    centres."""
    out = {}
    for i, side in enumerate(SIDES):
        src, tgt = arch.cfg.field(f"NEWEST_{side}"), arch.cfg.field(f"ADDED_{side}")
        W = arch.learned[f"weights.{i}"].numpy()
        rows = [int(src.centre(p)) for p in src.populations]
        cols = [int(tgt.centre(p)) for p in tgt.populations]
        out[side] = W[np.ix_(rows, cols)]
    return out


def readout(arch: Architecture, threshold: float = THRESHOLD) -> Plan:
    """The plan: X is a prerequisite of Y if W(X, Y) > threshold on a side where Y sits."""
    pw = pair_weights(arch)
    src = arch.cfg.field("NEWEST_R").populations
    tgt = arch.cfg.field("ADDED_R").populations
    plan = {}
    for j, y in enumerate(tgt):
        pre = {src[i] for side in PLACES[y] for i in np.nonzero(pw[side][:, j] > threshold)[0]}
        plan[y] = tuple(x for x in SUBGOALS if x in pre)
    return plan


def figures(arch: Architecture, history: dict, events, dt_s: float, title: str):
    """The fields' space-time with the events marked, and the learned W between populations."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dnf.figures import spacetime

    fields = spacetime(history, arch.cfg, ["NEWEST_R", "ADDED_R", "NEWEST_H", "ADDED_H"],
                       title=title, dt_s=dt_s, marks=[(t, sg) for t, sg in events])
    pw = pair_weights(arch)
    src = arch.cfg.field("NEWEST_R").populations
    tgt = arch.cfg.field("ADDED_R").populations
    weights, axes = plt.subplots(1, 2, figsize=(8, 4), constrained_layout=True)
    for ax, side in zip(axes, SIDES, strict=True):
        im = ax.imshow(pw[side], cmap="Greys", vmin=0, vmax=1)
        ax.set_xticks(range(len(tgt)))
        ax.set_xticklabels(tgt, rotation=60, ha="right", fontsize=7)
        ax.set_yticks(range(len(src)))
        ax.set_yticklabels(src, fontsize=7)
        ax.set_xlabel(f"ADDED_{side}")
        ax.set_ylabel(f"NEWEST_{side}")
        ax.set_title(f"learned W, side {side}", fontsize=9)
    weights.colorbar(im, ax=axes, shrink=0.8, label="W at the populations' centres")
    return fields, weights


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m joint.learn_plan", description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="exp5",
                    help="the scenario whose construction is the demonstration (default exp5)")
    ap.add_argument("--out", default="outputs/learn_plan", help="output folder")
    ap.add_argument("--threshold", type=float, default=THRESHOLD,
                    help=f"weight above which a pair is a prerequisite (default {THRESHOLD})")
    args = ap.parse_args(argv)
    if not (ROOT / "conf" / "scenario" / f"{args.scenario}.yaml").is_file():
        known = sorted(p.stem for p in (ROOT / "conf" / "scenario").glob("*.yaml"))
        ap.error(f"unknown scenario {args.scenario!r}; known: {', '.join(known)}")
    if not 0 < args.threshold < 1:
        ap.error(f"--threshold must be in (0, 1), got {args.threshold}")
    t0 = time.perf_counter()
    try:
        events = demonstration(args.scenario)
    except DemonstrationError as e:
        ap.error(str(e))
    dt_s = 0.05
    arch, hist = learn(events, dt_s=dt_s)
    plan = readout(arch, args.threshold)
    pw = pair_weights(arch)
    src = arch.cfg.field("NEWEST_R").populations
    tgt = arch.cfg.field("ADDED_R").populations
    paired, unpaired = {}, 0.0
    for j, y in enumerate(tgt):
        for side in SIDES:
            for i, x in enumerate(src):
                w = float(pw[side][i, j])
                if x in plan[y] and side in PLACES[y] and w > args.threshold:
                    paired[f"{x}->{y} ({side})"] = round(w, 4)
                else:
                    unpaired = max(unpaired, w)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    save(plan, out / "plan.yaml")
    arch.save_learned(out / "learned")
    equal = {s: set(p) for s, p in plan.items()} == {s: set(p) for s, p in FIXED.items()}
    print(f"demonstration: scenario {args.scenario}, {len(events)} sub-goals: "
          + " > ".join(sg for _, sg in events))
    print(f"learned plan (W > {args.threshold}):")
    for y, pre in plan.items():
        fixed = set(FIXED[y])
        print(f"  {y:<8} <- {', '.join(pre) or '-':<16} "
              f"{'= shipped' if set(pre) == fixed else 'shipped: ' + ', '.join(FIXED[y])}")
    print(f"paired weights {min(paired.values()):.3f}..{max(paired.values()):.3f}, largest "
          f"unpaired {unpaired:.2g}; equals the shipped plan: {'yes' if equal else 'NO'}")
    import matplotlib.pyplot as plt

    fields, weights = figures(arch, hist, events, dt_s,
                              f"learning the assembly plan from {args.scenario}")
    fields.savefig(out / "plan_learning.png", dpi=90)
    weights.savefig(out / "plan_weights.png", dpi=90)
    from torch.utils.tensorboard import SummaryWriter

    with SummaryWriter(str(out / "tb")) as tb:
        tb.add_figure("fields", fields)
        tb.add_figure("weights", weights)
        for k, w in paired.items():
            tb.add_scalar(f"W/{k}", w)
        tb.add_scalar("W/largest_unpaired", unpaired)
    plt.close(fields)
    plt.close(weights)
    summary = {"scenario": args.scenario, "events": [{"t": t, "subgoal": s} for t, s in events],
               "threshold": args.threshold, "plan": {s: list(p) for s, p in plan.items()},
               "equals_shipped": equal, "paired_weights": paired,
               "largest_unpaired_weight": float(f"{unpaired:.3g}"),
               "steps": len(next(iter(hist.values()))),
               "wall_s": round(time.perf_counter() - t0, 2),
               "files": ["plan.yaml", "learned.safetensors", "learned.json",
                         "plan_learning.png", "plan_weights.png", "tb/"]}
    write_json(out / "summary.json", summary)
    print(f"wrote {out}/ (plan.yaml, learned.*, summary.json, plan_*.png, tb/) in "
          f"{summary['wall_s']:.1f} s")
    return 0 if equal else 1


if __name__ == "__main__":
    sys.exit(main())
