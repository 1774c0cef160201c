"""Pictures of the world: a side view and the retina at key moments of each action.

    MUJOCO_GL=egl python -m robots.pictures          # or MUJOCO_GL=osmesa; writes docs/img/

Every sequence is replayed from its recorded `qpos` (the simulation itself is not rerun), so the
pictures show exactly the shipped demonstrations. Key moments: the start, the middle of the first
primitive, the middle of the second and the end. The retina row shows what the network sees
(`Vv`): grey other, green hands and glove, blue and red block halves.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

from runio.cli import Parser, existing_dir, guarded

CLASS_RGB = np.array([[0.55, 0.55, 0.55], [0.1, 0.8, 0.15], [0.1, 0.2, 0.9], [0.9, 0.1, 0.1]])
DEFAULT_OUT = Path(__file__).resolve().parent.parent / "docs" / "img"


def retina_rgb(Vv: np.ndarray) -> np.ndarray:
    """A (12, 16, 3) picture of one retina vector (values near 0, .375, .625, .875)."""
    cls = np.searchsorted([0.1875, 0.5, 0.75], np.asarray(Vv).reshape(12, 16))  # midpoints
    return CLASS_RGB[cls]


def key_steps(labels: np.ndarray) -> list[int]:
    """Start, middle of the first primitive, middle of the second, end."""
    labels = np.asarray(labels)
    moving = [i for i, label in enumerate(labels) if label != "H"]
    first = [i for i in moving if labels[i] == labels[moving[0]]]
    second = [i for i in moving if i > first[-1]]
    return [0, first[len(first) // 2], second[len(second) // 2], len(labels) - 1]


def _camera(view: str):
    import mujoco

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    if view == "side":
        cam.lookat[:] = [0.15, 0.0, 0.45]
        cam.distance, cam.azimuth, cam.elevation = 0.75, 90.0, -12.0
    else:  # overview from the robot's right, in front
        cam.lookat[:] = [0.25, 0.0, 0.45]
        cam.distance, cam.azimuth, cam.elevation = 1.3, 300.0, -30.0
    return cam


def render_frames(scene, qpos_seq: np.ndarray, view: str = "side", size=(320, 420)):
    """Render qpos states (T, nq) of the scene from `view`; returns (T, H, W, 3) uint8."""
    import mujoco

    m = scene.model
    d = mujoco.MjData(m)
    renderer = mujoco.Renderer(m, *size)
    try:
        opt = mujoco.MjvOption()
        opt.geomgroup[:] = 0
        opt.geomgroup[2] = 1
        frames = []
        for q in qpos_seq:
            d.qpos[:] = q
            mujoco.mj_forward(m, d)
            renderer.update_scene(d, camera=_camera(view), scene_option=opt)
            frames.append(renderer.render().copy())
        return np.stack(frames)
    finally:
        renderer.close()


def action_figure(demo, scene, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = key_steps(demo.labels)
    frames = render_frames(scene, demo.qpos[steps])
    fig, axes = plt.subplots(2, 4, figsize=(12, 5.6), gridspec_kw={"height_ratios": [1.35, 1]})
    for j, t in enumerate(steps):
        axes[0, j].imshow(frames[j])
        axes[0, j].set_title(f"step {t} ({demo.labels[t]})", fontsize=10)
        axes[1, j].imshow(retina_rgb(demo.Vv[t]), interpolation="nearest")
        axes[1, j].set_title("retina Vv", fontsize=9)
    for ax in axes.ravel():
        ax.set_xticks([])
        ax.set_yticks([])
    who = "robot" if demo.mode == "self" else f"demonstrator, view {demo.view_deg:+.0f} deg"
    fig.suptitle(f"{demo.action} ({who}, offset {demo.offset_cm:+.0f} cm)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def overview(scene, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frame = render_frames(scene, scene.home_qpos[None], view="overview", size=(480, 640))[0]
    plt.imsave(path, frame)


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m robots.pictures", description=__doc__.splitlines()[0])
    ap.add_argument("--demos", type=existing_dir, default=Path("data/demos"))
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = ap.parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    from robots.demos import load_demos
    from robots.model import SceneModel

    scene = SceneModel.load()
    demos = guarded(ap.prog, lambda: load_demos(args.demos))
    guarded(ap.prog, lambda: args.out.mkdir(parents=True, exist_ok=True))
    try:
        overview(scene, args.out / "scene.png")
    except Exception as e:  # no OpenGL: say so in one line instead of a driver traceback
        print(f"cannot render ({type(e).__name__}: {e}); set MUJOCO_GL=egl or osmesa "
              "(apt-get install -y libosmesa6)", file=sys.stderr)
        return 2
    chosen = [d for d in demos if d.offset_cm == 0 and d.view_deg in (0, 15)]
    for d in chosen:
        if d.mode == "other" and d.view_deg != 15:
            continue
        name = f"{d.mode}_{d.action}.png"
        action_figure(d, scene, args.out / name)
        print(f"wrote {args.out / name}")
    print(f"wrote {args.out / 'scene.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
