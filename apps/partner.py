"""The run behind `partner.py`: one joint task at the bench (conf/task/) with the trained model
of `outputs/latest` (or `checkpoint=`), the selector architecture (conf/dnf/selector.yaml)
expanded for that model's intentions.

Writes into the run folder: timeline.json (the partner's evidence per intention over time, every
decision with its time, the chosen intention and its IS, warnings, errors, novelty, the
hand-over, the executed outcome and its condition of satisfaction), summary.json (the headline:
reproduced or not, decision and hand-over times, outcome), <task>_fields.png and TensorBoard
(the fields' space-time beside the retina, the evidence), and <task>.mp4 (the side view with the
fields under it; skipped, with the reason in summary.json, without OpenGL or OpenCV).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from joint.scenario import merged
from mtrnn.checkpoint import json_path
from runio.atomic import write_json
from runio.checks import nonfinite
from runio.process import flush_denormals
from selector.loop import Bench, LoopConfig
from selector.task import TaskConfig

ROOT = Path(__file__).resolve().parent.parent


@dataclass
class PartnerApp:
    name: str = "partner"
    checkpoint: str = "outputs/latest"
    architecture: str = "conf/dnf/selector.yaml"
    task: TaskConfig = field(default_factory=TaskConfig)
    loop: LoopConfig = field(default_factory=LoopConfig)
    figures: bool = True
    tensorboard: bool = True
    video: bool = True
    threads: int = 1


def _arch_path(cfg: PartnerApp) -> Path:
    p = Path(cfg.architecture)
    return p if p.is_absolute() else ROOT / p


def validate(cfg: PartnerApp) -> list[str]:
    """Every problem that can be seen before the model is loaded (checked before Hydra makes a
    run folder): the config's values, the checkpoint's action list against the task (an action
    it has not learned), the architecture file and the knocked-out fields."""
    problems = nonfinite(cfg)
    if problems:
        return problems
    problems = cfg.loop.validate("loop")
    if not 1 <= cfg.threads <= 256:
        problems.append(f"threads must be in 1..256, got {cfg.threads}")
    js = json_path(cfg.checkpoint)
    learned = None
    if not js.is_file():
        problems.append(f"checkpoint {cfg.checkpoint!r}: no checkpoint there (train one with "
                        "`python train.py`)")
    else:
        try:
            learned = json.loads(js.read_text())["actions"]
        except (OSError, ValueError, KeyError, TypeError):
            learned = None           # a malformed checkpoint: Brain.load says what is wrong
    arch = _arch_path(cfg)
    fields = None
    try:
        import yaml

        doc = yaml.safe_load(arch.read_text())
        fields = [f.get("name") for f in doc.get("fields", []) if isinstance(f, dict)]
    except (OSError, AttributeError, ValueError) as e:
        problems.append(f"architecture {cfg.architecture!r}: cannot read ({e})")
    from selector.intentions import GOALS
    goals = sorted(p.stem for p in GOALS.glob("*.yaml"))
    return problems + cfg.task.validate(learned if isinstance(learned, list) else None, goals,
                                        fields)


def load(cfg: PartnerApp):
    """The brain and the selector architecture made for it (errors name what does not fit)."""
    from mtrnn.brain import Brain
    from selector.architecture import build
    from selector.intentions import goals, intentions

    brain = Brain.from_run(cfg.checkpoint)
    problems = cfg.task.validate(brain.actions)
    if problems:
        raise ValueError("; ".join(problems))
    arch = build(intentions(brain), list(goals()), _arch_path(cfg))
    return brain, arch


def summarise(tl: dict, task: TaskConfig) -> dict:
    turns = tl["turns"]
    first = next((d for d in tl["decisions"] if d["action"] != "warn"), None)
    return {"task": task.name, "kind": task.task, "goal": task.goal or None,
            "learned": tl["learned"], "reproduced": tl["reproduced"],
            "all_reproduced": all(tl["reproduced"].values()) if tl["reproduced"] else None,
            "decisions": merged([d["action"] for d in tl["decisions"]]),
            "decision_t": first["t"] if first else None,
            "hand_over_t": [t.get("t_hand_over") for t in turns],
            "enacted": [t.get("enacted") for t in turns],
            "outcome": [t.get("outcome") for t in turns],
            "goal_reached": turns[-1]["goal_reached"] if turns else None,
            "cos_t": [t.get("cos", {}).get("t") for t in turns],
            "warned_t": tl["warnings"][0]["t"] if tl["warnings"] else None,
            "novel_t": tl["novel"][0]["t"] if tl["novel"] else None,
            "notes": tl["notes"], "steps": tl["steps"], "wall_s": tl["wall_s"],
            "real_time_x": tl["real_time_x"]}


def run_app(cfg: PartnerApp, run_dir: Path, log=print) -> dict:
    import torch

    problems = validate(cfg)
    if problems:
        raise ValueError("; ".join(problems))
    torch.set_num_threads(cfg.threads)
    flush_denormals()
    brain, arch = load(cfg)
    tl, hist = Bench(cfg.task, brain, arch, cfg.loop).run()
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    t = cfg.task
    log(f"task {t.name} ({t.task}{', goal ' + t.goal if t.goal else ''}): {tl['steps']} "
        f"control steps ({tl['steps'] / 10:.1f} s) in {tl['wall_s']:.1f} s, "
        f"{tl['real_time_x']:.1f}x real time; learned {brain.actions}")
    for d in tl["decisions"]:
        log(f"  {d['s']:6.1f} s  decided {d['action']} ({d['phase']}'s turn)")
    for w in tl["warnings"]:
        log(f"  {w['s']:6.1f} s  warned the partner (its {w['partner_primitive']}); "
            f"{'it stops' if w['heeded'] else 'it goes on'}")
    for tr in tl["turns"]:
        cos = tr.get("cos", {})
        log(f"  round {tr['round']}: partner {tr['partner']} (recognised {tr['recognised']}), "
            f"robot {tr.get('enacted') or 'nothing'}, outcome {tr.get('outcome')}"
            + (f", CoS at {cos['t'] / 10:.1f} s" if cos.get("t") else "")
            + ("" if tr["goal_reached"] is None else
               f", goal {t.goal} {'reached' if tr['goal_reached'] else 'NOT reached'}"))
    for n in tl["notes"]:
        log("  " + n)
    rep = tl["reproduced"]
    if rep:
        log("  the architecture's logic: " + ", ".join(f"{k} {'yes' if v else 'NO'}"
                                                        for k, v in rep.items()))
    write_json(run_dir / "timeline.json", tl)
    summary = summarise(tl, t)
    if cfg.figures or cfg.tensorboard:
        from selector.figures import spacetime

        fig = spacetime(hist, tl, arch, title=f"{t.name}: {t.description}")
        if cfg.figures:
            fig.savefig(run_dir / f"{t.name}_fields.png", dpi=90)
            summary["figure"] = f"{t.name}_fields.png"
        if cfg.tensorboard:
            from torch.utils.tensorboard import SummaryWriter

            with SummaryWriter(str(run_dir / "tb")) as tb:
                tb.add_figure(f"fields/{t.name}", fig)
                for e in tl["evidence"]:
                    tb.add_scalars("evidence/posterior",
                                   dict(zip(tl["learned"], e["posterior"], strict=True)), e["t"])
                tb.add_text("timeline", "\n".join(
                    f"    {d['s']:.1f} s {d['action']}" for d in tl["decisions"]))
        import matplotlib.pyplot as plt
        plt.close(fig)
    if cfg.video:
        from selector.figures import video

        why = video(run_dir / f"{t.name}.mp4", hist, tl, arch)
        summary["video"] = f"{t.name}.mp4" if why is None else None
        if why:
            summary["video_skipped"] = why
            log(f"  video skipped: {why}")
    write_json(run_dir / "summary.json", summary)
    return summary
