"""Every scenario of conf/scenario/ against what the papers report.

    python -m joint.report                    # the table
    python -m joint.report --pictures docs/img   # also the README's space-time pictures
    python -m joint.report --plan outputs/learn_plan/plan.yaml   # with a learned plan

For each scenario: the paper's decision sequence (and errors, faces, emotions where it reports
them) beside ours, and the task times of Silva 2016 Experiment 4 beside the paper's Table 1.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from joint.scenario import ROOT, load_scenario, merged, run
from runio.cli import Parser, existing_dir

PAPER_EXP4_S = {"exp4_fear": 175.0, "exp4_neutral": 150.0, "exp4_happy": 110.0}
PICTURES = {"s51_anticipation": ["ASHA", "IL", "CSGL_next", "AEHA"],
            "exp2_2": ["ESL", "IL", "EML_intention", "AEHA"],
            "exp2_1": ["ESL", "IL", "EML_execution", "AEHA"]}


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m joint.report", description=__doc__.splitlines()[0])
    ap.add_argument("--pictures", type=existing_dir, default=None,
                    help="write space-time PNGs into this (existing) folder")
    ap.add_argument("--plan", default=None,
                    help="an assembly plan file (python -m joint.learn_plan writes one) swapped "
                         "in for the shipped plan")
    args = ap.parse_args(argv)
    plan = None
    if args.plan is not None:
        from joint.plan import PlanError
        from joint.plan import load as load_plan
        try:
            plan = load_plan(args.plan)
        except PlanError as e:
            ap.error(str(e))
        print(f"assembly plan: {args.plan}")
    t0 = time.perf_counter()
    rows, times, ok_all = [], {}, True
    for path in sorted((ROOT / "conf" / "scenario").glob("*.yaml")):
        cfg = load_scenario(path)
        want_pic = args.pictures is not None and cfg.name in PICTURES
        tl, hist = run(cfg, record=want_pic, plan=plan)
        rep = tl["reproduced"]
        ok = all(rep.values())
        ok_all &= ok
        got = merged([d["action"] for d in tl["decisions"]])
        rows.append((cfg.name, cfg.paper, ok, ", ".join(f"{k}{'' if v else ' NO'}"
                                                        for k, v in rep.items()), got,
                     tl["task_time_s"]))
        if cfg.name in PAPER_EXP4_S:
            times[cfg.name] = tl["task_time_s"]
        if want_pic:
            from dnf.config import load
            from dnf.figures import spacetime
            from joint.scenario import ARCHITECTURE

            fig = spacetime(hist, load(ARCHITECTURE), PICTURES[cfg.name],
                            title=f"{cfg.name} ({cfg.paper})", dt_s=tl["dt_s"],
                            marks=[(d["t"], d["action"]) for d in tl["decisions"]])
            out = Path(args.pictures) / f"joint_{cfg.name}.png"
            fig.savefig(out, dpi=90)
            print(f"wrote {out}")
    print(f"{'scenario':<17} {'paper':<32} {'reproduced':<10} checks / decisions")
    for name, paper, ok, checks, got, tt in rows:
        print(f"{name:<17} {paper:<32} {'yes' if ok else 'NO':<10} {checks}")
        print(f"{'':<17}   decisions: {' > '.join(got)}"
              + (f"; built at {tt:.1f} s" if tt is not None else ""))
    if times:
        print("\nSilva 2016 Experiment 4, time to build the lower section (paper: a person; "
              "here: the scripted partner, the robot's tempo set by the inferred emotion):")
        for k, paper in PAPER_EXP4_S.items():
            ours = times.get(k)
            print(f"  {k:<13} paper {paper:5.0f} s ({paper / PAPER_EXP4_S['exp4_neutral']:.2f}"
                  f" x neutral)   ours {ours:5.1f} s "
                  f"({ours / times['exp4_neutral']:.2f} x neutral)")
        order = times["exp4_fear"] > times["exp4_neutral"] > times["exp4_happy"]
        print(f"  fear > neutral > happy: {'yes' if order else 'NO'}")
        ok_all &= order
    print(f"\n{sum(r[2] for r in rows)}/{len(rows)} scenarios reproduce the papers "
          f"({time.perf_counter() - t0:.1f} s)")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
