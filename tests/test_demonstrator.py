"""The demonstrator step by step (robots.demonstrator), the hand-over and the occlusion of the
world (robots.env): what the joint tasks at the bench are built on."""

import numpy as np
import pytest

from robots.demonstrator import Demonstrator
from robots.env import Hoap3Env
from robots.outcome import judge, tilt_deg
from robots.teacher import Teacher


@pytest.fixture(scope="module")
def env():
    return Hoap3Env()


def act(env, demo, n=None):
    frames = [env.observe()]
    while (n is None or len(frames) <= n) and (o := demo.step()) is not None:
        frames.append(o)
    return frames


def test_step_by_step_is_the_recording(env):
    ep = Teacher(env).run("RK", mode="other", view_deg=-15.0).arrays()
    env.reset(mode="other", view_deg=-15.0)
    demo = Demonstrator(env)
    demo.begin("RK")
    frames = act(env, demo)
    assert demo.done
    for k in ("P", "Vd", "Vv", "block"):
        np.testing.assert_array_equal(np.array([getattr(o, k) for o in frames]), ep[k])


def test_first_primitive_then_hand_over_leaves_the_block_where_it_is(env):
    env.reset(mode="other")
    demo = Demonstrator(env)
    demo.begin("R")
    frames = act(env, demo)
    block = frames[-1].block
    assert judge(np.array([o.block for o in frames])).first == "R"
    obs = env.hand_over()
    assert env.mode == "self" and not env.grasping
    np.testing.assert_allclose(obs.block[:3], block[:3], atol=2e-3)
    env.step(env.home_arm)                 # the robot's arm targets are accepted now
    with pytest.raises(ValueError, match="not acting"):
        env.hand_over()


@pytest.mark.parametrize("stop_at", [40, 75])    # mid-lift (holding the block), mid-K approach
def test_a_stopped_demonstrator_sets_the_block_down_upright(env, stop_at):
    env.reset(mode="other")
    demo = Demonstrator(env)
    demo.begin("UK")
    frames = act(env, demo, stop_at)
    demo.stop()
    frames += act(env, demo)[1:]
    assert demo.stopped and demo.done and not env.grasping
    assert tilt_deg(frames[-1].block[3:]) < 5
    assert abs(frames[-1].block[2] - frames[0].block[2]) < 2e-3       # on the bench


def test_occlusion_hides_block_and_glove_from_the_retina_only(env):
    obs = env.reset(mode="other")
    seen = (obs.Vv > 0.5).sum()
    assert seen > 0
    env.occlude(True)
    hidden = env.step()
    assert (hidden.Vv > 0.5).sum() == 0                       # no blue, no red
    np.testing.assert_allclose(hidden.block, obs.block, atol=1e-4)   # the physics goes on
    env.occlude(False)
    assert (env.step().Vv > 0.5).sum() == seen
    env.occlude(True)
    assert (env.reset(mode="other").Vv > 0.5).sum() == seen   # a reset shows them again
