"""The environment's API: reset, step, observation scaling, noise, grasp rule, bad input."""

import numpy as np
import pytest

from robots.env import BLOCK_HOME, EnvConfig, Hoap3Env
from robots.model import BLOCK_BODY, CLASS_VALUES


@pytest.fixture(scope="module")
def env():
    return Hoap3Env()


def test_block_home_is_the_scenes(env):
    """The block's start is declared once in scene.xml; its `home` keyframe must agree."""
    b = env.scene.block_qpos
    np.testing.assert_array_equal(env.scene.home_qpos[b:b + 3], BLOCK_HOME)
    np.testing.assert_array_equal(env.model.body(BLOCK_BODY).pos, BLOCK_HOME)


def test_observation_shapes_and_ranges(env):
    obs = env.reset(offset_cm=1.0)
    assert obs.P.shape == (8,) and obs.Vd.shape == (2,) and obs.Vv.shape == (192,)
    assert ((0 <= obs.P) & (obs.P <= 1)).all() and ((0 <= obs.Vd) & (obs.Vd <= 1)).all()
    assert np.isin(obs.Vv, CLASS_VALUES).all()
    assert obs.block[1] == pytest.approx(0.017 + 0.01, abs=1e-3)
    # the block is in view at home: both halves seen
    assert (obs.classes == 2).any() and (obs.classes == 3).any()


def test_bad_input_is_refused(env):
    with pytest.raises(ValueError, match="mode must be one of"):
        env.reset(mode="watch")
    env.reset(mode="other")
    with pytest.raises(ValueError, match="'other' mode"):
        env.step(np.zeros(8))
    with pytest.raises(ValueError, match="must divide"):
        Hoap3Env(EnvConfig(control_hz=7.0))


def test_step_follows_targets(env):
    env.reset()
    target = env.home_arm.copy()
    target[0] += 0.3
    for _ in range(10):
        obs = env.step(target)
    assert env.data.qpos[env.scene.arm_qpos][0] == pytest.approx(target[0], abs=0.02)
    obs2 = env.step_scaled(obs.P)
    assert np.abs(obs2.P - obs.P).max() < 0.02


def test_noise_is_seeded_and_off_by_default():
    def run(cfg, seed=None):
        e = Hoap3Env(cfg)
        e.reset(seed=seed)
        return np.concatenate([e.step(e.home_arm).P for _ in range(5)])

    quiet = EnvConfig()
    noisy = EnvConfig(obs_noise=0.01, act_noise=0.01, seed=3)
    np.testing.assert_array_equal(run(quiet), run(quiet))
    np.testing.assert_array_equal(run(noisy), run(noisy))
    assert not np.array_equal(run(noisy), run(quiet))
    assert not np.array_equal(run(noisy, seed=4), run(noisy, seed=5))


def test_one_hand_touching_does_not_grasp(env):
    """The two-handed weld needs both hands on the block; one hand only pushes."""
    from robots.ik import HandIK

    env.reset()
    ik = HandIK(env.scene)
    b = env.block_pose()[:3]
    q = env.home_arm.copy()
    for s in np.linspace(0, 1, 15):
        q, _ = ik.solve("left", b + [0, 0.03 + 0.03 * (1 - s), 0], q, env.home_arm)
        env.step(q)
    assert env.hand_block_distances()[1] < 0.002 and not env.grasping
