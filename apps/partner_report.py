"""Every bench task (conf/task/*.yaml) against the architecture's logic, and the success of the
robot's enacted intentions over offsets and noise.

    python -m apps.partner_report                 # the tasks on outputs/latest (+ the first
                                                  # model it was continued from)
    python -m apps.partner_report --checkpoint tests/data/imitation --first tests/data/regression
    python -m apps.partner_report --sweep         # also offsets -2..+2 cm x noise seeds 0-2
    python -m apps.partner_report --models outputs/seeds   # one table per model pair there

A task about an unlearned action (`unlearned:`) runs on the first model, every other on the
model after imitation. Exit status 0 when every task follows the logic (and, with --sweep, every
imitation and completion task reaches its outcome in >= 90 % of the runs), else 1.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import replace
from pathlib import Path

from apps.partner import PartnerApp, load, summarise
from runio.cli import Parser, guarded
from selector.loop import Bench, LoopConfig
from selector.task import load_task

ROOT = Path(__file__).resolve().parent.parent
TASKS = ROOT / "conf" / "task"
OFFSETS = (-2.0, -1.0, 0.0, 1.0, 2.0)
NOISE = 0.005          # as mtrnn.execute's trials
SWEPT = ("imitate", "complete")


def first_of(checkpoint: str) -> str:
    """The run `checkpoint` was continued from (its summary's init_from), or itself."""
    p = Path(checkpoint)
    s = p / "summary.json" if p.is_dir() else p.parent / "summary.json"
    try:
        return json.loads(s.read_text()).get("init_from") or checkpoint
    except (OSError, ValueError):
        return checkpoint


def models_for(checkpoint: str, first: str | None):
    return {"imitated": load(PartnerApp(checkpoint=checkpoint))[0],
            "first": load(PartnerApp(checkpoint=first or first_of(checkpoint)))[0]}


def run_task(task, brain, loop: LoopConfig) -> dict:
    from selector.architecture import build
    from selector.intentions import goals, intentions

    problems = task.validate(brain.actions)
    if problems:
        return {"task": task.name, "skipped": "; ".join(problems)}
    arch = build(intentions(brain), list(goals()))
    tl, _ = Bench(task, brain, arch, loop).run()
    return summarise(tl, task)


def tasks_table(brains: dict, loop: LoopConfig) -> tuple[list[dict], bool]:
    rows, ok = [], True
    for path in sorted(TASKS.glob("*.yaml")):
        task = load_task(path)
        which = "first" if task.unlearned else "imitated"
        s = run_task(task, brains[which], loop) | {"model": which}
        ok &= bool(s.get("all_reproduced"))
        rows.append(s)
    return rows, ok


OUTCOME = ("enacted", "goal_reached", "outcome")   # the checks of what the robot achieved


def sweep(brains: dict, seeds=(0, 1, 2)) -> tuple[list[dict], bool]:
    """Each imitation and completion task over OFFSETS x noise seeds: how often the robot's
    enacted intention reached its outcome (its CoS, the shared goal), how often every check of
    the logic held too (no spurious warning, say), and the decision and hand-over times. The
    target: the outcome in >= 90 % of the runs."""
    rows, ok = [], True
    for path in sorted(TASKS.glob("*.yaml")):
        task = load_task(path)
        if task.task not in SWEPT or task.unlearned or task.knockout or \
                task.expect.warned_before_tip is not None:
            continue
        brain = brains["imitated"]
        runs, good, logic, dec, hand, chosen = 0, 0, 0, [], [], []
        for off in OFFSETS:
            for seed in seeds:
                t = replace(task, partner=[replace(p, offset_cm=off) for p in task.partner])
                s = run_task(t, brain, LoopConfig(noise=NOISE, seed=seed))
                if "skipped" in s:
                    break
                runs += 1
                good += all(v for k, v in s["reproduced"].items() if k in OUTCOME)
                logic += bool(s["all_reproduced"])
                dec.append(s["decision_t"])
                hand.append(s["hand_over_t"][0])
                chosen.append(s["enacted"][-1])
        if not runs:
            continue
        rows.append({"task": task.name, "runs": runs, "ok": good, "share": good / runs,
                     "logic": logic, "decision_t": dec, "hand_over_t": hand,
                     "enacted": chosen})
        ok &= good >= 0.9 * runs
    return rows, ok


def fields_ok(r: dict) -> bool:
    """Every check of the fields' choices held (decisions, errors, novelty, their timing), the
    outcome aside: what the robot's own execution achieved is in OUTCOME."""
    return all(v for k, v in r["reproduced"].items() if k not in OUTCOME)


def format_tasks(rows: list[dict]) -> str:
    out = [f"{'task':<22} {'model':<9} {'logic':<6} {'fields':<6} {'decisions':<18} "
           f"{'decided':>7} {'hand-over':>9}  outcome / notes"]
    for r in rows:
        if "skipped" in r:
            out.append(f"{r['task']:<22} {r['model']:<9} {'skip':<6} {r['skipped']}")
            continue
        dec = " > ".join(r["decisions"]) or "-"
        d = f"{r['decision_t'] / 10:.1f}s" if r["decision_t"] is not None else "-"
        h = ",".join(f"{x / 10:.1f}s" for x in r["hand_over_t"] if x is not None) or "-"
        extra = ", ".join(str(o) for o in r["outcome"])
        if r["novel_t"] is not None:
            extra += f"; novel at {r['novel_t'] / 10:.1f}s"
        if r["warned_t"] is not None:
            extra += f"; warned at {r['warned_t'] / 10:.1f}s"
        fails = [k for k, v in r["reproduced"].items() if not v]
        logic = "yes" if r["all_reproduced"] else "NO"
        fok = "yes" if fields_ok(r) else "NO"
        out.append(f"{r['task']:<22} {r['model']:<9} {logic:<6} {fok:<6} {dec:<18} {d:>7} "
                   f"{h:>9}  {extra}" + (f"  (not: {', '.join(fails)})" if fails else ""))
    return "\n".join(out)


def _median_s(v: list[int]) -> str:
    return f"{v[len(v) // 2] / 10:.1f}" if v else "-"


def format_sweep(rows: list[dict]) -> str:
    out = [f"{'task':<22} {'outcome':>9} {'logic':>9}   decision / hand-over (s, median)"]
    for r in rows:
        dec = sorted(x for x in r["decision_t"] if x is not None)
        hand = sorted(x for x in r["hand_over_t"] if x is not None)
        out.append(f"{r['task']:<22} {r['ok']:>3} / {r['runs']:<3} {r['logic']:>3} / "
                   f"{r['runs']:<3}   {_median_s(dec)} / {_median_s(hand)}")
    return "\n".join(out)


def report(checkpoint: str, first: str | None, do_sweep: bool) -> bool:
    t0 = time.perf_counter()
    brains = models_for(checkpoint, first)
    print(f"models: {checkpoint} {brains['imitated'].actions}, first "
          f"{first or first_of(checkpoint)} {brains['first'].actions}")
    rows, ok = tasks_table(brains, LoopConfig())
    print(format_tasks(rows))
    n = sum(bool(r.get("all_reproduced")) for r in rows)
    f = sum(fields_ok(r) for r in rows if "reproduced" in r)
    print(f"{n}/{len(rows)} tasks follow the architecture's logic in full; the fields' choices "
          f"in {f}/{len(rows)} (the rest: the enacted intention's own execution)")
    if do_sweep:
        srows, sok = sweep(brains)
        print(f"\noffsets {', '.join(f'{o:+g}' for o in OFFSETS)} cm x noise seeds 0-2 "
              f"(noise {NOISE}):")
        print(format_sweep(srows))
        ok &= sok
    print(f"({time.perf_counter() - t0:.0f} s)")
    return ok


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m apps.partner_report", description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoint", default="outputs/latest",
                    help="the model after imitation (default outputs/latest)")
    ap.add_argument("--first", default=None,
                    help="the first model (default: the run --checkpoint continued)")
    ap.add_argument("--sweep", action="store_true",
                    help="also run the imitation and completion tasks over offsets and noise")
    ap.add_argument("--models", default=None,
                    help="a folder of <seed>/first and <seed>/imitated runs: a table each")
    a = ap.parse_args(argv)
    if a.models:
        pairs = sorted(p for p in Path(a.models).glob("*") if (p / "imitated").is_dir())
        if not pairs:
            ap.error(f"--models: no <seed>/imitated runs in {a.models!r}")
        ok = True
        for p in pairs:
            print(f"\n== {p.name} ==")
            ok &= guarded(ap.prog, lambda p=p: report(str(p / "imitated"), str(p / "first"),
                                                     a.sweep))
        return 0 if ok else 1
    return 0 if guarded(ap.prog, lambda: report(a.checkpoint, a.first, a.sweep)) else 1


if __name__ == "__main__":
    sys.exit(main())
