"""Pictures of a bench run: the fields' space-time beside the retina (TensorBoard, PNG), the
partner's evidence over time, and an mp4 of the side view with the fields drawn under it.

All are functions of the run's history (fields over control steps, the robot's qpos and retina
classes per step) and timeline; the video needs OpenGL (MUJOCO_GL=egl, or osmesa) and OpenCV,
and `video` says why it was skipped where there is none.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: the fields shown, top to bottom: what the robot sees, infers, monitors and does
SHOWN = ("AOL_first", "ASL", "IL", "EML", "COMPLETE", "IMITATE", "AEL")


def spacetime(history: dict, timeline: dict, arch, fields=SHOWN, title: str = ""):
    """Each field's u over control steps (rows: neurons, populations labelled), the evidence's
    posterior per intention, retina snapshots, and the decisions marked."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from robots.pictures import CLASS_RGB

    names = [f for f in fields if f in history["fields"]]
    n = len(names) + 2
    fig, axes = plt.subplots(n, 1, figsize=(11, 1.3 * n + 1.2), sharex=True)
    T = len(history["fields"][names[0]]) if names else 0
    for ax, f in zip(axes, names, strict=False):
        u = history["fields"][f]
        ax.imshow(u.T, aspect="auto", origin="lower", cmap="RdBu_r", vmin=-8, vmax=8,
                  extent=(0, T, 0, u.shape[1]), interpolation="nearest")
        cfg = arch.field(f)
        ax.set_yticks([float(cfg.centre(p)) for p in cfg.populations])
        ax.set_yticklabels(cfg.populations, fontsize=6)
        ax.set_ylabel(f, fontsize=8)
    ax = axes[len(names)]
    ev = timeline["evidence"]
    if ev:
        t = [e["t"] for e in ev]
        post = np.array([e["posterior"] for e in ev])
        for i, a in enumerate(timeline["learned"]):
            ax.plot(t, post[:, i], label=a)
        ax.legend(fontsize=6, ncol=len(timeline["learned"]), loc="upper left")
    ax.set_ylabel("evidence\nposterior", fontsize=8)
    ax.set_ylim(-0.05, 1.05)
    ax = axes[-1]
    cls = history.get("classes")
    if cls is not None and len(cls):
        picks = np.linspace(0, len(cls) - 1, min(12, len(cls))).astype(int)
        strip = np.concatenate([np.pad(CLASS_RGB[cls[k]], ((0, 0), (0, 1), (0, 0)),
                                       constant_values=1.0) for k in picks], 1)
        ax.imshow(strip, aspect="auto", extent=(0, T, 0, 1), interpolation="nearest")
        ax.set_ylabel("retina", fontsize=8)
        ax.set_yticks([])
    for a in axes:
        for d in timeline["decisions"]:
            a.axvline(d["t"], color="k", lw=0.8, ls=":")
        for tr in timeline["turns"]:
            if tr.get("t_hand_over") is not None:
                a.axvline(tr["t_hand_over"], color="g", lw=1.0)
    axes[0].set_title(title + "  (dotted: decisions; green: the robot's turn)", fontsize=9)
    axes[-1].set_xlabel("control step (0.1 s)")
    fig.tight_layout()
    return fig


def video(path: Path | str, history: dict, timeline: dict, arch, fps: int = 10,
          size=(240, 320)) -> str | None:
    """The side view over the run with the fields' current activity drawn under it, as an
    mp4 at `fps` (10: real time). Returns None, or why it was skipped."""
    try:
        import cv2
    except ImportError:
        return "no OpenCV (pip install opencv-python-headless)"
    import os

    from robots.model import SceneModel
    from robots.pictures import render_frames

    qpos = history.get("qpos")
    if qpos is None or not len(qpos):
        return "no states recorded"
    if not os.environ.get("MUJOCO_GL") and not os.environ.get("DISPLAY"):
        return "no OpenGL context: set MUJOCO_GL=egl or osmesa (apt-get install -y libosmesa6)"
    try:
        frames = render_frames(SceneModel.load(), np.asarray(qpos), view="side", size=size)
    except Exception as e:  # no OpenGL context: the MuJoCo renderer raises several kinds
        return (f"no OpenGL ({type(e).__name__}); set MUJOCO_GL=egl or osmesa "
                "(apt-get install -y libosmesa6)")
    H, W = size
    rows = [f for f in SHOWN if f in history["fields"]]
    strip_h = 14 * len(rows)
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (W, H + strip_h))
    if not out.isOpened():
        return "OpenCV cannot write mp4 here"
    decided = {d["t"]: d["action"] for d in timeline["decisions"]}
    label = ""
    for t, frame in enumerate(frames):
        img = np.full((H + strip_h, W, 3), 255, np.uint8)
        img[:H] = frame
        label = decided.get(t, label)
        for r, f in enumerate(rows):
            u = history["fields"][f][min(t, len(history["fields"][f]) - 1)]
            act = np.clip((u + 8) / 16, 0, 1)
            bar = cv2.resize((act[None] * 255).astype(np.uint8), (W - 60, 10),
                             interpolation=cv2.INTER_NEAREST)
            y = H + 14 * r + 2
            img[y:y + 10, 60:] = cv2.applyColorMap(bar, cv2.COLORMAP_JET)[..., ::-1]
            cv2.putText(img, f, (2, y + 9), cv2.FONT_HERSHEY_SIMPLEX, 0.3, (0, 0, 0), 1)
        cv2.putText(img, f"t {t / 10:5.1f} s  {label}", (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                    (0, 0, 0), 1)
        out.write(img[..., ::-1])
    out.release()
    return None
