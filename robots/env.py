"""The HOAP-3 bench world: a plain Python environment over the MuJoCo scene.

    env = Hoap3Env()
    obs = env.reset(offset_cm=0.0, view_deg=0.0, mode="self")
    obs = env.step(arm_target)            # 8 arm joint targets (rad), one control step

Each control step (10 Hz by default) holds the arm position targets for `substeps` physics steps,
switches the grasp welds, reads the retina and lets the neck PID choose the next neck command.
`Observation` carries the paper's inputs (Arie et al. 2011 Sec 3.1): P (8 arm joints scaled to
[0, 1] by range), Vd (2 neck joints, likewise) and Vv (16 x 12 retina, 192 values in {0, .375,
.625, .875}), plus the block pose used by the outcome checks.

Modes: in `self` mode the robot acts and the demonstrator's glove is parked at its chest; in
`other` mode the robot keeps its arms at home and watches the demonstrator, whose glove follows
`glove_target` (a world point) through a mocap-driven `connect` equality.

Grasps (documented simplification of the paper's hands): the block is welded to the robot's left
hand once *both* hands are within `grip_mm` of it (checked at the neck rate), and released at the
physics step in which either hand has moved `release_mm` farther from it than the closest it came
while gripping; the weld keeps the relative pose at the moment it switched on. The generous
`grip_mm` stands in for the compliance of real fingers, so a hand a few millimetres short of a
face still holds; releasing on opening (not at a fixed gap) keeps the welded hand from dragging
the block away as both hands open. The
demonstrator's one-handed grasp is switched by its script (`glove_grip=True`).

Noise (off by default): Gaussian sensor noise on P and Vd (scaled units) and actuator noise on
the arm targets (rad), drawn from a generator seeded by `EnvConfig.seed` at each reset.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import mujoco
import numpy as np

from robots.model import (
    BLOCK_BODY,
    BLOCK_GEOM,
    CLASS_VALUES,
    GLOVE_GEOM,
    HAND_GEOMS,
    SCENE_XML,
    SceneModel,
    scale,
    unscale,
)
from robots.neck import NeckPID, NeckPIDConfig
from robots.retina import VISUAL_GROUP, RayRetina
from runio.checks import is_real, show

MODES = ("self", "other")
#: Block centre at offset 0 (m, world), 1.7 cm left of the midline. HOAP-3's shoulder roll cannot
#: swing an arm across the midline, so each hand reaches only ~1-2 cm past it: from here both
#: hands can grasp the block at +3 cm and the left hand can still knock it over after a right
#: move from -3 cm (found by sweeping the teacher; 1.6 or 1.8 cm fails one of them). Declared
#: once, as the block body's `pos` in scene.xml (its `home` keyframe must agree; tests check it).
BLOCK_HOME = np.array([float(v) for v in ET.parse(SCENE_XML).find(
    f".//body[@name='{BLOCK_BODY}']").get("pos").split()])
#: Object offsets (cm along the bench) and demonstrator views (deg) a reset accepts: the block
#: stays on the bench and in the retina's view (the teacher is swept over +-3 cm, +-25 deg).
OFFSET_CM = (-6.0, 6.0)
VIEW_DEG = (-45.0, 45.0)


def placement_problems(name: str, values, bounds: tuple[float, float]) -> list[str]:
    """The config check of offsets or views: finite numbers within `bounds`."""
    bad = [v for v in values if not (is_real(v) and bounds[0] <= v <= bounds[1])]
    if bad:
        return [f"{name} must be numbers in [{bounds[0]:g}, {bounds[1]:g}], got "
                f"{', '.join(map(show, bad))}"]
    return []


#: The visual geoms `Hoap3Env.occlude` hides from the retina, and the geom group they go to
#: meanwhile (one no camera or ray includes).
OCCLUDABLE = ("block_blue", "block_red", "glove_visual")
OCCLUDED_GROUP = 5


#: Where the demonstrator's glove rests (demonstrator frame: x toward its torso, z up from bench).
GLOVE_PARK = np.array([0.27, 0.17, 0.12])


@dataclass
class EnvConfig:
    control_hz: float = 10.0
    # The neck loop runs faster than the arms' control rate, as a servo loop would; at 10 Hz the
    # red region slips over 2 cells off centre while the block falls (K) or is set down (U).
    neck_hz: float = 50.0
    obs_noise: float = 0.0
    act_noise: float = 0.0
    seed: int = 0
    touch_mm: float = 2.0       # the demonstrator's glove grips within this distance
    grip_mm: float = 6.0        # the robot's two-handed grip engages within this distance
    release_mm: float = 4.0     # ... and lets go once a hand opens this much
    neck: NeckPIDConfig = field(default_factory=NeckPIDConfig)


@dataclass
class Observation:
    P: np.ndarray       # (8,) arm joints, [0, 1]
    Vd: np.ndarray      # (2,) neck joints, [0, 1]
    Vv: np.ndarray      # (192,) retina values, row-major 12 x 16
    block: np.ndarray   # (7,) block position and quaternion (w, x, y, z)
    classes: np.ndarray  # (12, 16) retina colour classes 0..3
    t: float
    own: np.ndarray | None = None   # (12, 16) bool: cells showing the robot's own body


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def _quat_inv(q: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_negQuat(out, q)
    return out


class Hoap3Env:
    def __init__(self, cfg: EnvConfig | None = None, path=SCENE_XML):
        self.cfg = cfg or EnvConfig()
        # A model of its own: reset writes the demonstrator's view and the welds' relative
        # poses into it.
        self.scene = SceneModel.load(path)
        self.model = self.scene.model
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.substeps = int(round(1.0 / (self.cfg.control_hz * m.opt.timestep)))
        self.neck_every = int(round(1.0 / (self.cfg.neck_hz * m.opt.timestep)))
        if self.substeps < 1 or self.neck_every < 1 or self.substeps % self.neck_every:
            raise ValueError(f"control_hz={self.cfg.control_hz} and neck_hz={self.cfg.neck_hz} "
                             f"must divide the physics rate {1 / m.opt.timestep:g} Hz, the neck "
                             "rate being a multiple of the control rate")
        self.retina = RayRetina(self.scene)
        self.neck = NeckPID(self.cfg.neck, float(m.cam_fovy[self.retina.cam]), self.retina.width,
                            self.retina.height, self.scene.neck_range)
        sid = self.scene.id
        self._block_body = sid(mujoco.mjtObj.mjOBJ_BODY, BLOCK_BODY)
        self._block_geom = sid(mujoco.mjtObj.mjOBJ_GEOM, BLOCK_GEOM)
        self._hand_geoms = [sid(mujoco.mjtObj.mjOBJ_GEOM, g) for g in HAND_GEOMS]
        self._glove_geom = sid(mujoco.mjtObj.mjOBJ_GEOM, GLOVE_GEOM)
        self._occludable = [sid(mujoco.mjtObj.mjOBJ_GEOM, g) for g in OCCLUDABLE]
        self._grasp = sid(mujoco.mjtObj.mjOBJ_EQUALITY, "grasp")
        self._glove_grasp = sid(mujoco.mjtObj.mjOBJ_EQUALITY, "glove_grasp")
        self._demo_body = sid(mujoco.mjtObj.mjOBJ_BODY, "demonstrator")
        self._demo_base_pos = m.body_pos[self._demo_body].copy()
        self._mocap = int(m.body_mocapid[sid(mujoco.mjtObj.mjOBJ_BODY, "demo_target")])
        self._fromto = np.zeros(6)
        self.home_arm = self.scene.home_qpos[self.scene.arm_qpos].copy()
        self.mode = "self"
        self.view_deg = 0.0
        self.offset_cm = 0.0
        self.rng = np.random.default_rng(self.cfg.seed)
        self.arm_target = self.home_arm.copy()
        self._knock: np.ndarray | None = None     # a wrench for the next control step

    # -- set-up ---------------------------------------------------------------------------
    def reset(self, offset_cm: float = 0.0, view_deg: float = 0.0, mode: str = "self",
              seed: int | None = None) -> Observation:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        problems = placement_problems("offset_cm", [offset_cm], OFFSET_CM) + \
            placement_problems("view_deg", [view_deg], VIEW_DEG)
        if problems:
            raise ValueError("; ".join(problems))
        m, d = self.model, self.data
        self.occlude(False)
        self.mode, self.offset_cm, self.view_deg = mode, float(offset_cm), float(view_deg)
        self.rng = np.random.default_rng(self.cfg.seed if seed is None else seed)
        mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
        # The demonstrator's base turns about the vertical axis through the block's home.
        half = np.deg2rad(view_deg) / 2
        m.body_quat[self._demo_body] = [np.cos(half), 0.0, 0.0, np.sin(half)]
        d.mocap_pos[self._mocap] = self.glove_world(GLOVE_PARK)
        b = self.scene.block_qpos
        d.qpos[b:b + 3] = BLOCK_HOME + [0.0, offset_cm / 100.0, 0.0]
        d.qpos[b + 3:b + 7] = [1, 0, 0, 0]
        d.eq_active[self._grasp] = 0
        d.eq_active[self._glove_grasp] = 0
        d.xfrc_applied[:] = 0.0
        self._knock = None
        self.arm_target = self.home_arm.copy()
        d.ctrl[self.scene.arm_act] = self.arm_target
        mujoco.mj_forward(m, d)
        # Let the block come to rest on the bench and the neck find it before step 0.
        self.neck.reset(d.qpos[self.scene.neck_qpos])
        for _ in range(25):
            self._physics(self.neck_every)
            self._track()
        return self.observe()

    def glove_world(self, p_demo: np.ndarray) -> np.ndarray:
        """A point in the demonstrator's frame (its base on the bench) in world coordinates."""
        c, s = np.cos(np.deg2rad(self.view_deg)), np.sin(np.deg2rad(self.view_deg))
        x, y, z = p_demo
        return self._demo_base_pos + np.array([c * x - s * y, s * x + c * y, z])

    # -- stepping -------------------------------------------------------------------------
    def step(self, arm_target: np.ndarray | None = None, glove_target: np.ndarray | None = None,
             glove_grip: bool = False) -> Observation:
        """Advance one control step. `arm_target`: 8 joint angles (rad), clipped to the ranges;
        None keeps the last target. `glove_target` (world, m) and `glove_grip` drive the
        demonstrator and are ignored in self mode."""
        d, sc = self.data, self.scene
        if arm_target is not None:
            if self.mode == "other":
                raise ValueError("in 'other' mode the robot watches: arm targets are not accepted")
            self.arm_target = np.clip(np.asarray(arm_target, float), sc.arm_range[:, 0],
                                      sc.arm_range[:, 1])
        target = self.arm_target
        if self.cfg.act_noise > 0:
            target = target + self.rng.normal(0, self.cfg.act_noise, 8)
        d.ctrl[sc.arm_act] = np.clip(target, sc.arm_range[:, 0], sc.arm_range[:, 1])
        if self.mode == "other" and glove_target is not None:
            d.mocap_pos[self._mocap] = glove_target
        self._set_glove_grip(glove_grip and self.mode == "other")
        if self._knock is not None:
            d.xfrc_applied[self._block_body] = self._knock
        for _ in range(self.substeps // self.neck_every):
            self._physics(self.neck_every)
            self._track()
            self._update_grasp()
        if self._knock is not None:
            d.xfrc_applied[self._block_body] = 0.0
            self._knock = None
        return self.observe()

    def knock(self, torque_nm=(0.0, 0.0, 0.0), force_n=(0.0, 0.0, 0.0)) -> None:
        """A perturbation of the block, as an experimenter's flick: the grasp lets go of it and
        it gets this wrench (world frame, about its centre) for the next control step."""
        self.data.eq_active[self._grasp] = 0
        self._knock = np.r_[np.asarray(force_n, float), np.asarray(torque_nm, float)]

    def step_scaled(self, p_target: np.ndarray) -> Observation:
        """`step` with the arm target given as a scaled P vector in [0, 1]."""
        return self.step(unscale(np.clip(p_target, 0, 1), self.scene.arm_range))

    def _physics(self, n: int) -> None:
        m, d, g = self.model, self.data, self._grasp
        for _ in range(n):
            mujoco.mj_step(m, d)
            # Release the two-handed weld the moment a hand leaves the block, so the hand the
            # block is welded to cannot drag it away when it opens first.
            if d.eq_active[g]:
                dist = self.hand_block_distances()
                np.minimum(self._grip_min, dist, out=self._grip_min)
                if (dist - self._grip_min).max() > self.cfg.release_mm / 1000:
                    d.eq_active[g] = 0

    def _track(self) -> None:
        ids = self.retina.geom_ids(self.data)
        self._classes = self.retina.classes(self.data, ids)
        self._own = self.retina.own(ids)
        self.data.ctrl[self.scene.neck_act] = self.neck.update(self._classes)

    def hand_over(self) -> Observation:
        """The demonstrator's turn ends and the robot's begins, the block left where it is:
        the glove lets go and is parked (as in "self" mode), and from now on the robot's arm
        targets are accepted. Returns the observation after one control step."""
        if self.mode != "other":
            raise ValueError("hand_over: the demonstrator is not acting ('self' mode already)")
        self._set_glove_grip(False)
        self.data.mocap_pos[self._mocap] = self.glove_world(GLOVE_PARK)
        self.mode = "self"                  # the arms hold their home target meanwhile
        return self.step()

    def occlude(self, hidden: bool) -> None:
        """Hide the block and the demonstrator's glove from the retina (or show them again): the
        rays pass through them to what lies behind, so the cells they covered read the
        background class, as behind a screen of that class. The physics is unchanged."""
        group = OCCLUDED_GROUP if hidden else VISUAL_GROUP
        for g in self._occludable:
            self.model.geom_group[g] = group

    # -- grasps ---------------------------------------------------------------------------
    def _distance(self, g1: int, g2: int, cap: float = 0.05) -> float:
        return mujoco.mj_geomDistance(self.model, self.data, g1, g2, cap, self._fromto)

    def hand_block_distances(self) -> np.ndarray:
        return np.array([self._distance(g, self._block_geom) for g in self._hand_geoms])

    def _update_grasp(self) -> None:
        d = self.data
        if self.mode == "self" and not d.eq_active[self._grasp]:
            dist = self.hand_block_distances()
            if dist.max() < self.cfg.grip_mm / 1000:
                self._grip_min = dist
                self._weld_here(self._grasp)

    def _set_glove_grip(self, grip: bool) -> None:
        d = self.data
        if grip and not d.eq_active[self._glove_grasp]:
            if self._distance(self._glove_geom, self._block_geom) < self.cfg.touch_mm / 1000:
                self._weld_here(self._glove_grasp)
        elif not grip:
            d.eq_active[self._glove_grasp] = 0

    def _weld_here(self, eq: int) -> None:
        """Switch weld `eq` on, holding body2 where it is now relative to body1."""
        m, d = self.model, self.data
        b1, b2 = m.eq_obj1id[eq], m.eq_obj2id[eq]
        R1 = d.xmat[b1].reshape(3, 3)
        m.eq_data[eq, 3:6] = R1.T @ (d.xpos[b2] - d.xpos[b1])
        m.eq_data[eq, 6:10] = _quat_mul(_quat_inv(d.xquat[b1]), d.xquat[b2])
        d.eq_active[eq] = 1

    @property
    def glove_target(self) -> np.ndarray:
        return self.data.mocap_pos[self._mocap]

    @property
    def grasping(self) -> bool:
        return bool(self.data.eq_active[self._grasp] or self.data.eq_active[self._glove_grasp])

    # -- observation ----------------------------------------------------------------------
    def block_pose(self) -> np.ndarray:
        b = self.scene.block_qpos
        return self.data.qpos[b:b + 7].copy()

    def readings(self, noise: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """The arm's and the neck's joint readings, scaled (P, Vd); with `noise`, the sensor
        noise of `EnvConfig.obs_noise` added (what `observe` reports), else as the teacher's
        recordings have them."""
        d, sc = self.data, self.scene
        P = scale(d.qpos[sc.arm_qpos], sc.arm_range)
        Vd = scale(d.qpos[sc.neck_qpos], sc.neck_range)
        if noise and self.cfg.obs_noise > 0:
            P = P + self.rng.normal(0, self.cfg.obs_noise, P.shape)
            Vd = Vd + self.rng.normal(0, self.cfg.obs_noise, Vd.shape)
        # Soft joint limits let a joint pass its range by a hair; encoders report the range.
        return np.clip(P, 0, 1), np.clip(Vd, 0, 1)

    def observe(self) -> Observation:
        P, Vd = self.readings(noise=True)
        return Observation(P=P, Vd=Vd, Vv=CLASS_VALUES[self._classes].ravel(),
                           block=self.block_pose(), classes=self._classes.copy(),
                           t=float(self.data.time), own=self._own.copy())
