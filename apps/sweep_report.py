"""The results of many runs as one table and one picture: `python -m apps.report <sweep dir>`.

A sweep folder is what `python train.py -m ...` writes (Hydra's `multirun/<date>/<time>_<name>`):
one numbered folder per job, each with `.hydra/overrides.yaml` and, once the job has finished,
`summary.json`. Each finished job is a row: its overrides and its headline figures (the
`pipeline.headline` of `experiment=pipeline`, else the same figures from a training run's
summary, `apps.pipeline.headline`), then mean / min / max rows. Jobs still running, killed or
failed are listed below the table with the reason (a failed job's `error:` line from its log),
so the report works on a sweep that has not finished. Writes `report.png` (each figure across
the runs) and TensorBoard hparams (`tb_report/`, one run per job) into the sweep folder.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from apps.pipeline import PipelineConfig, headline


def jobs(root: Path) -> list[Path]:
    """The job folders of a sweep, in job order."""
    found = [d for d in root.iterdir()
             if d.is_dir() and (d / ".hydra" / "overrides.yaml").is_file()]
    return sorted(found, key=lambda d: (not d.name.isdigit(), int(d.name) if d.name.isdigit()
                                        else 0, d.name))


def overrides(job: Path) -> list[str]:
    import yaml

    try:
        out = yaml.safe_load((job / ".hydra" / "overrides.yaml").read_text())
    except (OSError, yaml.YAMLError):
        return []
    return [str(o) for o in out] if isinstance(out, list) else []


def figures_of(summary: dict) -> dict[str, float]:
    pipe = summary.get("pipeline")
    if isinstance(pipe, dict) and isinstance(pipe.get("headline"), dict):
        return pipe["headline"]
    return headline(summary, None, None, PipelineConfig())


def why_not(job: Path) -> str:
    """Why a job has no summary.json: its log's error line, else that it has not finished."""
    for log in sorted(job.glob("*.log")):
        errors = [ln for ln in log.read_text(errors="replace").splitlines() if " error: " in ln
                  or ln.startswith("error: ")]
        if errors:
            return errors[-1].split("error: ", 1)[1]
    return "no summary.json yet (still running, or stopped)"


def collect(root: Path) -> tuple[list[dict], list[dict]]:
    """(finished runs: job, overrides, figures; unfinished: job, overrides, reason)."""
    done, other = [], []
    for job in jobs(root):
        ov = overrides(job)
        s = job / "summary.json"
        if not s.is_file():
            other.append({"job": job.name, "overrides": ov, "reason": why_not(job)})
            continue
        try:
            summary = json.loads(s.read_text())
            figs = figures_of(summary)
        except (OSError, ValueError, KeyError, TypeError) as e:
            other.append({"job": job.name, "overrides": ov,
                          "reason": f"summary.json unreadable ({type(e).__name__}: {e})"})
            continue
        done.append({"job": job.name, "overrides": ov, "figures": figs, "summary": summary})
    return done, other


def fmt(key: str, v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if key.startswith("mse"):
        return f"{v:.6f}"
    if key.endswith("wall_s"):
        return f"{v:.0f}"
    if key.startswith("plans_"):
        return f"{v:g}"
    return f"{100 * v:.0f}%"


def table(done: list[dict], other: list[dict], figures: list[str] | None = None,
          markdown: bool = False) -> str:
    """A row per finished run, a column per figure (all, or `figures` in that order), then
    mean, min and max; as aligned text, or as a Markdown table."""
    if not done:
        lines = ["no finished runs"]
    else:
        keys = list(dict.fromkeys(k for r in done for k in r["figures"]))
        if figures:
            unknown = [f for f in figures if f not in keys]
            if unknown:
                raise ValueError(f"--figures: unknown {', '.join(unknown)}; the runs have "
                                 f"{', '.join(keys)}")
            keys = list(figures)
        varied = _varied(done + other)
        head = ["run"] + keys
        rows = [[f"{r['job']} {' '.join(varied(r))}".strip()]
                + [fmt(k, r["figures"].get(k)) for k in keys] for r in done]
        for name, f in (("mean", lambda xs: sum(xs) / len(xs)), ("min", min), ("max", max)):
            rows.append([name] + [fmt(k, f(xs)) if (xs := [r["figures"][k] for r in done
                                                           if k in r["figures"]]) else "-"
                                  for k in keys])
        if markdown:
            lines = ["| " + " | ".join(x) + " |" for x in [head, ["---"] * len(head)] + rows]
        else:
            w = [max(len(x[i]) for x in [head] + rows) for i in range(len(head))]
            lines = ["  ".join(c.rjust(w[i]) if i else c.ljust(w[i]) for i, c in enumerate(x))
                     for x in [head] + rows]
    for r in other:
        lines.append(f"not finished: {r['job']} {' '.join(r['overrides'])}: {r['reason']}")
    return "\n".join(lines)


def _varied(runs: list[dict]):
    """The overrides that differ between runs (the sweep's axes), per run."""
    common = set.intersection(*(set(r["overrides"]) for r in runs)) if runs else set()
    return lambda r: [o for o in r["overrides"] if o not in common]


def picture(done: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(dict.fromkeys(k for r in done for k in r["figures"]))
    cols = 4
    rows = max(1, math.ceil(len(keys) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.2 * rows), squeeze=False)
    varied = _varied(done)
    labels = [" ".join(varied(r)) or r["job"] for r in done]
    if max(map(len, labels)) > 24:           # e.g. an Optuna trial's drawn floats: job numbers
        labels = [r["job"] for r in done]
    for ax, k in zip(axes.flat, keys, strict=False):
        xs = [i for i, r in enumerate(done) if k in r["figures"]]
        ys = [done[i]["figures"][k] for i in xs]
        ax.plot(xs, ys, "o", color="tab:blue")
        if ys:
            ax.axhline(sum(ys) / len(ys), color="grey", lw=0.8, ls="--")
        ax.set_title(k, fontsize=9)
        ax.set_xticks(range(len(done)), labels, rotation=60, fontsize=6)
        ax.tick_params(axis="y", labelsize=7)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def hparams(done: list[dict], folder: Path) -> None:
    from torch.utils.tensorboard import SummaryWriter

    varied = _varied(done)
    for r in done:
        hp = dict(o.split("=", 1) for o in varied(r) if "=" in o) or {"job": r["job"]}
        with SummaryWriter(str(folder / r["job"])) as w:
            w.add_hparams(hp, {f"hparam/{k}": float(v) for k, v in r["figures"].items()},
                          run_name=".")


def report(root: Path, figures: list[str] | None = None, markdown: bool = False) -> str:
    """The table (and report.png, tb_report/ and, for an Optuna study, study.png in `root`)."""
    root = Path(root)
    if not jobs(root):
        raise ValueError(f"{root}: not a sweep folder (no job folders with .hydra/overrides.yaml;"
                         " a sweep is what `python train.py -m ...` writes under multirun/)")
    done, other = collect(root)
    if done:
        picture(done, root / "report.png")
        hparams(done, root / "tb_report")
        study_picture(root, done)
    return table(done, other, figures, markdown) + best_trial(root)


def study_picture(root: Path, done: list[dict]) -> None:
    """An Optuna study's trials as `study.png`: the first two searched parameters, each trial
    coloured by its objective (the jobs' `objective` figure), the best one ringed."""
    import yaml

    path = root / "optimization_results.yaml"
    if not path.is_file():
        return
    from apps.cli import objective

    best = yaml.safe_load(path.read_text()).get("best_params", {})
    keys = list(best)[:2]
    pts = []
    for r in done:
        ov = dict(o.split("=", 1) for o in r["overrides"] if "=" in o)
        try:
            cfg = yaml.safe_load((root / r["job"] / ".hydra" / "config.yaml").read_text())
            pts.append([float(ov[k]) for k in keys] + [objective(r["summary"], cfg["objective"])])
        except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError):
            continue
    if len(keys) != 2 or not pts:
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 4))
    sc = ax.scatter([p[0] for p in pts], [p[1] for p in pts], c=[p[2] for p in pts],
                    cmap="viridis_r", s=40)
    ax.scatter([best[keys[0]]], [best[keys[1]]], s=160, facecolors="none", edgecolors="red")
    ax.set_xlabel(keys[0])
    ax.set_ylabel(keys[1])
    if "lr" in keys[0]:
        ax.set_xscale("log")
    fig.colorbar(sc, label=cfg.get("objective", "objective"))
    ax.set_title(f"{len(pts)} trials; best ringed")
    fig.tight_layout()
    fig.savefig(root / "study.png", dpi=110)
    plt.close(fig)


def best_trial(root: Path) -> str:
    """The best trial of an Optuna sweep (its optimization_results.yaml), if there is one."""
    import yaml

    path = root / "optimization_results.yaml"
    if not path.is_file():
        return ""
    try:
        res = yaml.safe_load(path.read_text())
        params = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                           for k, v in res["best_params"].items())
        return f"\nbest trial ({res.get('name', 'sweeper')}): {params}: {res['best_value']:.6g}"
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError) as e:
        return f"\n{path}: unreadable ({type(e).__name__})"
