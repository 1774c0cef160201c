"""The paper's numbers beside ours (Arie et al. 2011 Sec 3.2), from the runs' summary.json files.

    python -m apps.report [--outputs outputs]
    python -m apps.report multirun/<date>/<time>_<name>   # a sweep: a row per run

Takes the newest run of each kind under outputs/: `*_train` (first training, RK UK UL),
`*_imitate_rl` (RL added from the demonstrator only) and `*_plan_left` (planning for `left`).
"""

from __future__ import annotations

import json
from pathlib import Path

from runio.cli import Parser, existing_dir, guarded

PAPER = {
    "mse1": "0.000733 (12000 epochs, ~5 h)",
    "mse2": "0.000591 (+3000 epochs, ~75 min)",
    "regen": "100% (offsets -2..+2 cm, 3 trials)",
    "imit": "100%",
    "plans": "RL and UL",
    "iis": "most starts -> RL or UL (Fig 17)",
    "plan_time": "~50 min per start (2000 iterations)",
}


def read_summary(path: Path) -> dict:
    """A run's summary.json; one clear error naming it if it is not a JSON object."""
    try:
        s = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: cannot be read as JSON ({e})") from e
    if not isinstance(s, dict):
        raise ValueError(f"{path}: not a run summary (a JSON object)")
    return s


def newest(outputs: Path, suffix: str) -> dict | None:
    runs = sorted(p for p in outputs.glob(f"*/*{suffix}") if (p / "summary.json").exists())
    return read_summary(runs[-1] / "summary.json") | {"_dir": str(runs[-1])} if runs else None


def _exec(s: dict, actions) -> str:
    ex = s.get("execution", {})
    parts = [f"{a} {ex[a]['ok']}/{ex[a]['runs']}" for a in actions if a in ex]
    return ", ".join(parts) if parts else "not run"


def report(outputs: Path) -> str:
    first, second = newest(outputs, "_train"), newest(outputs, "_imitate_rl")
    base = Path(second["init_from"]) / "summary.json" if second and second.get("init_from") \
        else None
    if base is not None and base.exists():     # the first training the imitation continued
        first = read_summary(base) | {"_dir": str(base.parent)}
    plan = newest(outputs, "_plan_left")
    rows = [("quantity", "paper", "ours")]

    def mse(s):
        return "no run" if s is None else (f"{s['mse']:.6f} ({s['epochs']} epochs, "
                                           f"{s['wall_s']:.0f} s)")
    rows.append(("MSE, first training", PAPER["mse1"], mse(first)))
    rows.append(("MSE, second training (RL added)", PAPER["mse2"], mse(second)))
    rows.append(("regeneration, trained actions", PAPER["regen"],
                 "no run" if first is None else _exec(first, tuple(first["actions"]))))
    rows.append(("imitation, RL executed", PAPER["imit"],
                 "no run" if second is None else _exec(second, ("RL",))))
    if second is not None and "recognition" in second:
        r = second["recognition"]
        rows.append(("recognition of 12 demonstrator sequences", "(not reported)",
                     f"{100 * r['accuracy']:.0f}% ({r['wall_s']:.0f} s)"))
    if plan is None:
        rows.append(("plans for goal=left", PAPER["plans"], "no run"))
    else:
        found = ", ".join(f"{p['label']} (d {p['distance']:.4f}, executed "
                          f"{'ok' if p.get('executed_outcome_ok') else 'NOT ok'})"
                          for p in plan["plans"]) or "none"
        rows.append(("plans for goal=left", PAPER["plans"], found))
        if "iis_map" in plan:
            sh = plan["iis_map"]["share"]
            rows.append(("IIS map (121 starts)", PAPER["iis"],
                         f"{100 * (sh.get('RL', 0) + sh.get('UL', 0)):.0f}% -> RL or UL"))
        rows.append(("planning time", PAPER["plan_time"],
                     f"{plan['search_wall_s']:.1f} s for {len(plan['start_labels'])} starts"))
    w = [max(len(r[i]) for r in rows) for i in range(3)]
    return "\n".join(f"{a:<{w[0]}}  {b:<{w[1]}}  {c}" for a, b, c in rows)


def main(argv: list[str] | None = None) -> None:
    ap = Parser(prog="python -m apps.report")
    ap.add_argument("--outputs", type=existing_dir, default="outputs")
    ap.add_argument("sweep", nargs="?", type=existing_dir, default=None,
                    help="a sweep folder (python train.py -m ...): one row per run")
    ap.add_argument("--figures", default="",
                    help="a sweep's columns, comma-separated (default: every figure)")
    ap.add_argument("--markdown", action="store_true", help="a sweep's table in Markdown")
    a = ap.parse_args(argv)
    if a.sweep is not None:
        from apps.sweep_report import report as sweep_report

        figures = [f for f in a.figures.split(",") if f]
        print(guarded(ap.prog, lambda: sweep_report(a.sweep, figures, a.markdown)))
        return
    print(guarded(ap.prog, lambda: report(a.outputs)))


if __name__ == "__main__":
    main()
