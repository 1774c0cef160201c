"""The MJCF matches the HOAP-3 numbers of docs/design.md and follows the Menagerie layout."""

import mujoco
import numpy as np
import pytest

from robots.model import ARM_JOINTS, SceneModel, scale, unscale


@pytest.fixture(scope="module")
def scene():
    return SceneModel.load()


@pytest.mark.parametrize("body,mass", [
    ("chest", 3.26), ("r_shoulder_link", 0.210), ("r_upper_arm_link", 0.234),
    ("r_yaw_link", 0.1965), ("r_forearm_link", 0.216), ("l_shoulder_link", 0.210),
    ("l_upper_arm_link", 0.234), ("l_yaw_link", 0.1965), ("l_forearm_link", 0.216),
    ("neck_link", 0.071), ("head", 0.412), ("block", 0.1),
])
def test_masses_within_5_percent(scene, body, mass):
    assert scene.model.body(body).mass[0] == pytest.approx(mass, rel=0.05)


def test_inertias_are_physical(scene):
    m = scene.model
    for b in range(1, m.nbody):
        if m.body_mass[b] == 0:
            continue
        i = np.sort(m.body_inertia[b])
        assert (i > 0).all() and i[0] + i[1] >= i[2] * (1 - 1e-6), m.body(b).name


def test_kinematics(scene):
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_forward(m, d)  # qpos0: arms hanging straight down
    chest = d.body("chest").xpos
    for side, y in (("r", -0.111), ("l", 0.111)):
        np.testing.assert_allclose(d.body(f"{side}_shoulder_link").xpos - chest, [-0.035, y, 0.125])
        elbow = d.body(f"{side}_forearm_link").xpos
        assert np.linalg.norm(elbow - d.body(f"{side}_shoulder_link").xpos) == pytest.approx(0.111)
        hand_end = d.site(f"{side}_hand").xpos[2] - m.geom(f"{side}_hand_collision").size[0]
        assert elbow[2] - hand_end == pytest.approx(0.171, abs=1e-6)
    np.testing.assert_allclose(d.body("neck_link").xpos - chest, [-0.035, 0, 0.125])
    np.testing.assert_allclose(d.body("head").xpos - d.body("neck_link").xpos, [0.015, 0, 0.103])
    np.testing.assert_allclose(d.cam("eye").xpos - d.body("head").xpos, [0.06, 0, 0], atol=1e-9)


def test_joint_ranges_deg(scene):
    deg = {"shoulder_pitch": (-90, 140), "upper_arm_yaw": (-90, 90), "elbow": (-115, 0)}
    for j in ARM_JOINTS:
        lo, hi = np.degrees(scene.model.joint(j).range)
        key = j[2:]
        if key == "shoulder_roll":
            expect = (-90, 0) if j[0] == "r" else (0, 90)
        else:
            expect = deg[key]
        assert (lo, hi) == pytest.approx(expect), j
    assert np.degrees(scene.model.joint("neck_pan").range) == pytest.approx((-60, 60))
    assert np.degrees(scene.model.joint("neck_tilt").range) == pytest.approx((-15, 45))


def test_menagerie_layout(scene):
    m = scene.model
    for g in range(m.ngeom):
        visual = m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0
        assert m.geom_group[g] == (2 if visual else 3), m.geom(g).name
    assert m.nu == 10 and all(m.actuator_gaintype == mujoco.mjtGain.mjGAIN_FIXED)
    home = m.key("home")
    assert home.qpos.shape == (m.nq,)
    for site in ("r_hand", "l_hand", "glove", "block_center"):
        assert m.site(site) is not None


def test_scale_round_trip(scene):
    q = scene.home_qpos[scene.arm_qpos]
    p = scale(q, scene.arm_range)
    assert ((0 <= p) & (p <= 1)).all()
    np.testing.assert_allclose(unscale(p, scene.arm_range), q)
