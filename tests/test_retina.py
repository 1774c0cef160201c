"""The ray-cast retina: values, speed-independent checks, and agreement with OpenGL."""

import numpy as np
import pytest

from robots.demos import load_demos
from robots.env import Hoap3Env
from robots.model import CLASS_VALUES


def test_retina_sees_hands_and_block():
    env = Hoap3Env()
    env.reset()
    demo = next(d for d in load_demos() if d.action == "UK" and d.mode == "self")
    seen = np.searchsorted([0.1, 0.5, 0.7], demo.Vv)
    assert set(np.unique(seen)) == {0, 1, 2, 3}  # hands appear while they grasp
    assert np.isin(env.retina(env.data), CLASS_VALUES).all()


def _renderer(model):
    mujoco = pytest.importorskip("mujoco")
    try:
        return mujoco.Renderer(model, 240, 320)
    except Exception as e:  # no OpenGL on this machine
        pytest.skip(f"no OpenGL context ({type(e).__name__}: {e})")


@pytest.mark.gl
def test_ray_retina_agrees_with_opengl():
    import mujoco

    from robots.retina import render_classes

    env = Hoap3Env()
    renderer = _renderer(env.model)
    try:
        agree = []
        for demo in load_demos()[::3]:
            for t in range(0, demo.steps, 15):
                env.data.qpos[:] = demo.qpos[t]
                mujoco.mj_forward(env.model, env.data)
                ray = env.retina.classes(env.data)
                gl = render_classes(renderer, env.scene, env.data)
                agree.append((ray == gl).mean())
    finally:
        renderer.close()
    assert min(agree) >= 0.90, f"worst agreement {min(agree):.3f}"
