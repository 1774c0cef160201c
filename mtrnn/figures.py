"""Figures for TensorBoard and the README: time courses like Arie et al. (2011) Fig 11 and
imagined vs real retina images."""

from __future__ import annotations

import numpy as np

JOINTS = ("shoulder pitch", "shoulder roll", "upper-arm yaw", "elbow")


def time_courses(brain, demos: list) -> matplotlib.figure.Figure:  # noqa: F821
    """Per trained action: right-arm joints (teaching vs closed-loop imagery) and IS neurons."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    actions = brain.actions
    fig, axes = plt.subplots(2, len(actions), figsize=(4 * len(actions), 5.5), sharex=True,
                             squeeze=False)
    for j, a in enumerate(actions):
        own = [d for d in demos if d.action == a and d.mode == "self" and d.offset_cm == 0]
        img = brain.imagine(brain.is_of(a)[None], steps=brain.lengths[a])
        for k in range(4):
            line, = axes[0, j].plot(img["P"][0][:, k], label=JOINTS[k])
            if own:
                axes[0, j].plot(own[0].P[:, k], "--", color=line.get_color(), lw=0.8)
        axes[0, j].set_title(f"{a}: right arm (solid imagery, dashed taught)", fontsize=9)
        axes[0, j].set_ylim(0, 1)
        for k, c in enumerate(("tab:red", "tab:blue")):
            axes[1, j].plot(img["is_neurons"][0][:, k], color=c, label=f"IS unit {k + 1}")
        axes[1, j].set_ylim(0, 1)
        axes[1, j].set_xlabel("step")
        axes[1, j].set_title("IS neurons (slow context)", fontsize=9)
    axes[0, 0].legend(fontsize=7)
    axes[1, 0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def execution_courses(panels: list[dict]) -> matplotlib.figure.Figure:  # noqa: F821
    """Block trajectories of executed actions beside the taught one: per panel {"title",
    "taught": (T, 7) block poses or None, "runs": {label: (T, 7)}}; rows: the block's sideways
    position y (left is up) and its height z above the start, in cm."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(panels), figsize=(3.2 * len(panels), 4.8), sharex=True,
                             squeeze=False)
    for j, p in enumerate(panels):
        runs = ({"taught": p["taught"]} if p["taught"] is not None else {}) | p["runs"]
        for label, b in runs.items():
            style = dict(color="k", ls="--", lw=0.9) if label == "taught" else {}
            axes[0, j].plot(100 * b[:, 1], label=label, **style)
            axes[1, j].plot(100 * (b[:, 2] - b[0, 2]), label=label, **style)
        axes[0, j].set_title(p["title"], fontsize=9)
        axes[0, j].legend(fontsize=6)
        axes[1, j].set_xlabel("step")
    axes[0, 0].set_ylabel("block y (cm)")
    axes[1, 0].set_ylabel("block z - start (cm)")
    fig.tight_layout()
    return fig


def retina_strip(imagined: np.ndarray, real: np.ndarray, every: int = 15) -> np.ndarray:
    """(3, H, W) image: imagined retina frames on top, the real ones below, every `every` steps."""
    from robots.pictures import retina_rgb

    T = min(len(imagined), len(real))
    cols = []
    for t in range(0, T, every):
        cols.append(np.concatenate([retina_rgb(np.clip(imagined[t], 0, 0.875)),
                                    np.ones((1, 16, 3)), retina_rgb(real[t])], 0))
        cols.append(np.ones((25, 1, 3)))
    img = np.concatenate(cols, 1)
    return np.repeat(np.repeat(img, 6, 0), 6, 1).transpose(2, 0, 1)


def log_figure(writer, tag: str, fig, run_dir, step: int = 0) -> None:
    """Write a figure to TensorBoard (at `step`) and as run_dir/figures/<tag>.png (for people
    without TB), both from one rendering (`add_figure` would draw it again: ~0.6 s for the
    21x21 IS map's labels); the figure is closed."""
    from pathlib import Path

    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    out = Path(run_dir) / "figures" / (tag.replace("/", "_") + ".png")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.set_dpi(110)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    rgb = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    plt.imsave(out, rgb)
    writer.add_image(tag, rgb, step, dataformats="HWC")
    plt.close(fig)
