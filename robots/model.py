"""The compiled HOAP-3 bench scene and the names and index maps everything else uses.

The observation scaling follows Arie et al. (2011) Sec 3.1 and Fig 11: each joint angle is mapped
to [0, 1] by its joint range, the P vector being the 8 arm joints (right arm pitch, roll, yaw,
elbow, then the left arm) and Vd the 2 neck joints (pan, tilt).
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import mujoco
import numpy as np

MJCF_DIR = Path(__file__).resolve().parent / "hoap3_mjcf"
SCENE_XML = MJCF_DIR / "scene.xml"

ARM_JOINTS = (
    "r_shoulder_pitch", "r_shoulder_roll", "r_upper_arm_yaw", "r_elbow",
    "l_shoulder_pitch", "l_shoulder_roll", "l_upper_arm_yaw", "l_elbow",
)
NECK_JOINTS = ("neck_pan", "neck_tilt")
HAND_SITES = {"right": "r_hand", "left": "l_hand"}
HAND_GEOMS = ("r_hand_collision", "l_hand_collision")
BLOCK_BODY = "block"
BLOCK_GEOM = "block_collision"
GLOVE_GEOM = "glove_collision"

#: Retina colour classes (Arie et al. 2011 Sec 3.1): other, green, blue, red.
CLASS_VALUES = np.array([0.0, 0.375, 0.625, 0.875])
OTHER, GREEN, BLUE, RED = 0, 1, 2, 3
#: Visual geoms and the colour class each one shows; every other geom is OTHER.
GEOM_CLASSES = {
    "r_hand_visual": GREEN,
    "l_hand_visual": GREEN,
    "glove_visual": GREEN,
    "block_blue": BLUE,
    "block_red": RED,
}


def mjcf_sha256() -> str:
    """Hash of the two MJCF files without their comments, recorded with the demonstrations
    they were made with (a changed comment changes no number of the model)."""
    h = hashlib.sha256()
    for name in ("hoap3.xml", "scene.xml"):
        h.update(re.sub(rb"<!--.*?-->", b"", (MJCF_DIR / name).read_bytes(), flags=re.S))
    return h.hexdigest()


def quiet_log_file() -> None:
    """MuJoCo's warnings to the console only: by default it also appends them to a
    MUJOCO_LOG.TXT in the working directory (a user's repo or data folder)."""
    log = getattr(mujoco, "MjLogConfig", None)     # mujoco >= 4
    if log is not None:
        c = log.get()
        if c.logto_file:
            c.logto_file = False
            c.set()


@dataclass(frozen=True)
class SceneModel:
    """An `mujoco.MjModel` of the scene plus the index maps of the parts we read and drive."""

    model: mujoco.MjModel

    @classmethod
    def load(cls, path: Path | str = SCENE_XML) -> SceneModel:
        quiet_log_file()
        return cls(mujoco.MjModel.from_xml_path(str(path)))

    def _jid(self, name: str) -> int:
        return mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)

    def id(self, kind: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(self.model, kind, name)
        if i < 0:
            raise KeyError(f"{kind.name} {name!r} not in the scene")
        return i

    @cached_property
    def arm_qpos(self) -> np.ndarray:
        return np.array([self.model.jnt_qposadr[self._jid(j)] for j in ARM_JOINTS])

    @cached_property
    def arm_dof(self) -> np.ndarray:
        return np.array([self.model.jnt_dofadr[self._jid(j)] for j in ARM_JOINTS])

    @cached_property
    def neck_qpos(self) -> np.ndarray:
        return np.array([self.model.jnt_qposadr[self._jid(j)] for j in NECK_JOINTS])

    @cached_property
    def arm_range(self) -> np.ndarray:
        """(8, 2) joint limits in radians."""
        return np.array([self.model.jnt_range[self._jid(j)] for j in ARM_JOINTS])

    @cached_property
    def neck_range(self) -> np.ndarray:
        return np.array([self.model.jnt_range[self._jid(j)] for j in NECK_JOINTS])

    @cached_property
    def arm_act(self) -> np.ndarray:
        return np.array([self.id(mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in ARM_JOINTS])

    @cached_property
    def neck_act(self) -> np.ndarray:
        return np.array([self.id(mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in NECK_JOINTS])

    @cached_property
    def block_qpos(self) -> int:
        return int(self.model.jnt_qposadr[self._jid("block")])

    @cached_property
    def block_qvel(self) -> int:
        return int(self.model.jnt_dofadr[self._jid("block")])

    @cached_property
    def geom_class(self) -> np.ndarray:
        """Colour class of every geom id (OTHER for all but the hands, glove and block halves)."""
        cls = np.zeros(self.model.ngeom, dtype=np.int8)
        for name, c in GEOM_CLASSES.items():
            cls[self.id(mujoco.mjtObj.mjOBJ_GEOM, name)] = c
        return cls

    @cached_property
    def home_qpos(self) -> np.ndarray:
        return self.model.key("home").qpos.copy()


def scale(x: np.ndarray, rng: np.ndarray) -> np.ndarray:
    """Joint angles (radians) to [0, 1] by joint range (Arie et al. 2011 Fig 11)."""
    return (x - rng[:, 0]) / (rng[:, 1] - rng[:, 0])


def unscale(p: np.ndarray, rng: np.ndarray) -> np.ndarray:
    """[0, 1] back to joint angles in radians."""
    return rng[:, 0] + np.asarray(p) * (rng[:, 1] - rng[:, 0])
