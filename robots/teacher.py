"""Scripted teacher (the robot's own actions) and one-armed demonstrator (the observed actions).

Arie et al. (2011) Sec 3.1: a tutor guided both of the robot's hands through RK, UK, UL (and, as a
reference only, RL), from and back to the same home posture, with the block 2 cm left, centred and
2 cm right; a demonstrator showed the same actions with one hand, seen from the front and from
15 deg either side. Here each primitive is a short list of Cartesian hand waypoints computed from
the block's pose when the primitive starts; between waypoints the hands follow minimum-jerk
straight lines, turned into joint targets by damped least-squares IK each control step (straight
lines, so that a carried block does not dip into the bench), and every primitive ends with a
minimum-jerk joint-space return to home. Contacts do the moving:

- R, U, L (robot): both hands close on the block's sides; the env welds the block to the hands
  while both touch it (see `robots.env`); they carry it right by `right_m`, lift it by `lift_m`
  and set it down, or carry it to `left_y`, then open and go home.
- K (robot): the left hand comes down beside the block's left face, high, and pushes toward
  the right until the block tips over.
- Demonstrator: the glove grips the block from the top for R, U, L (its script switches the
  weld) and pushes its left face, high, for K.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robots.env import GLOVE_PARK, Hoap3Env
from robots.ik import HandIK
from robots.model import scale
from robots.outcome import ACTIONS

HALF_W = 0.02      # block half width (y) and half depth (x), m
HALF_H = 0.04      # block half height, m
HAND_R = 0.015     # robot hand sphere radius
GLOVE_R = 0.025    # glove sphere radius
HOLD_STEPS = 5     # still steps at home before and after an action


@dataclass(frozen=True)
class TeacherConfig:
    right_m: float = 0.02      # R carries the block this far to the right
    # ... but not beyond here. It clamps no taught placement, only the workspace check's -3 cm
    # (1.7 cm there); the teacher's own K still follows carries to y = -4.5 cm
    # (docs/results.md, *Why RK fails at -3 cm*)
    min_y: float = -0.03
    lift_m: float = 0.05       # U lifts by this much
    u_set_down_m: float = 0.0  # ... and sets it down this far to the right (-y) of where it was
    carry_lift_m: float = 0.02  # R and L carry the block this high above the bench
    left_y: float = 0.065      # L carries the block here (the outcome's left region is >= 0.05)
    squeeze_m: float = 0.01    # hands aim this far inside the block's faces (margin for imagery)
    grasp_dz: float = -0.01    # hands close this far above the block's centre (lower reaches more)
    open_m: float = 0.03       # gap between a hand and a face before closing / after opening
    push_h: float = 0.07       # K pushes this high above the bench (tips above ~h_w / mu)
    push_m: float = 0.045      # ... and this far past the face
    push_steps: int = 6        # ... in this many control steps (fast: momentum helps it tip)


@dataclass
class Segment:
    primitive: str
    steps: int
    right: np.ndarray | None = None   # hand / glove waypoint (world); None: joint-space home
    left: np.ndarray | None = None
    grip: bool = False                # demonstrator only: glove weld requested


@dataclass
class Episode:
    action: str
    mode: str
    offset_cm: float
    view_deg: float
    P: list = field(default_factory=list)
    Vd: list = field(default_factory=list)
    Vv: list = field(default_factory=list)
    block: list = field(default_factory=list)
    qpos: list = field(default_factory=list)
    target: list = field(default_factory=list)
    labels: list = field(default_factory=list)

    def add(self, env: Hoap3Env, obs, label: str) -> None:
        self.P.append(obs.P)
        self.Vd.append(obs.Vd)
        self.Vv.append(obs.Vv)
        self.block.append(obs.block)
        self.qpos.append(env.data.qpos.copy())
        self.target.append(scale(env.arm_target, env.scene.arm_range))
        self.labels.append(label)

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "P": np.asarray(self.P, np.float64), "Vd": np.asarray(self.Vd, np.float64),
            "Vv": np.asarray(self.Vv, np.float64), "block": np.asarray(self.block, np.float64),
            "qpos": np.asarray(self.qpos, np.float64),
            "target": np.asarray(self.target, np.float64),
            "labels": np.asarray(self.labels, dtype="<U1"),
        }


def min_jerk(n: int) -> np.ndarray:
    """Minimum-jerk phase s(t) = 10t^3 - 15t^4 + 6t^5 at t = 1/n .. 1."""
    t = np.arange(1, n + 1) / n
    return 10 * t**3 - 15 * t**4 + 6 * t**5


# -- the robot's primitives ----------------------------------------------------------------------
def _grasp_carry(cfg: TeacherConfig, p: str, b: np.ndarray, dest: np.ndarray) -> list[Segment]:
    """Close both hands on the block at b, carry it to dest (via a 1 cm lift), set it down, open."""
    y_in = HALF_W + HAND_R - cfg.squeeze_m
    y_out = HALF_W + HAND_R + cfg.open_m
    side = np.array([0.0, 1.0, 0.0])
    up = np.array([0.0, 0.0, cfg.carry_lift_m if p != "U" else cfg.lift_m])
    segs = [
        Segment(p, 12, right=b - y_out * side, left=b + y_out * side),
        Segment(p, 6, right=b - y_in * side, left=b + y_in * side),
        Segment(p, 3, right=b - y_in * side, left=b + y_in * side),
        Segment(p, 8, right=b + up - y_in * side, left=b + up + y_in * side),
    ]
    if p == "U":
        segs.append(Segment(p, 5, right=b + up - y_in * side, left=b + up + y_in * side))
    else:
        segs.append(Segment(p, 12, right=dest + up - y_in * side, left=dest + up + y_in * side))
    segs += [
        Segment(p, 8, right=dest - y_in * side, left=dest + y_in * side),
        Segment(p, 2, right=dest - y_in * side, left=dest + y_in * side),
        Segment(p, 6, right=dest - y_out * side, left=dest + y_out * side),
        Segment(p, 12),
    ]
    return segs


def robot_primitive(cfg: TeacherConfig, p: str, block: np.ndarray, right_home: np.ndarray,
                    ) -> list[Segment]:
    b = block[:3].copy()
    if p in "RUL":
        b[2] += cfg.grasp_dz
    if p == "R":
        dest = b + [0.0, max(-cfg.right_m, cfg.min_y - b[1]), 0.0]
        return _grasp_carry(cfg, p, b, dest)
    if p == "U":
        return _grasp_carry(cfg, p, b, b - [0.0, cfg.u_set_down_m, 0.0])
    if p == "L":
        return _grasp_carry(cfg, p, b, np.array([b[0], cfg.left_y, b[2]]))
    if p == "K":
        z = block[2] - HALF_H + cfg.push_h
        y0 = b[1] + HALF_W + HAND_R
        return [
            Segment(p, 12, right=right_home, left=np.array([b[0], y0 + 0.02, z + 0.04])),
            Segment(p, 6, right=right_home, left=np.array([b[0], y0 + 0.005, z])),
            Segment(p, cfg.push_steps, right=right_home,
                    left=np.array([b[0], y0 - cfg.push_m, z])),
            Segment(p, 6, right=right_home, left=np.array([b[0], y0 - cfg.push_m + 0.02,
                                                           z + 0.04])),
            Segment(p, 12),
        ]
    raise ValueError(f"unknown primitive {p!r}; primitives are R, U, K, L")


# -- the demonstrator's primitives --------------------------------------------------------------
def demo_primitive(cfg: TeacherConfig, p: str, block: np.ndarray, park: np.ndarray,
                   ) -> list[Segment]:
    b = block[:3].copy()
    top = HALF_H + GLOVE_R
    above = np.array([0.0, 0.0, top + 0.05])
    on = np.array([0.0, 0.0, top - 0.003])
    if p in "RUL":
        if p == "R":
            dest = b + [0.0, max(-cfg.right_m, cfg.min_y - b[1]), 0.0]
        elif p == "L":
            dest = np.array([b[0], cfg.left_y, b[2]])
        else:
            dest = b
        up = np.array([0.0, 0.0, cfg.lift_m if p == "U" else 0.01])
        segs = [
            Segment(p, 12, right=b + above),
            Segment(p, 6, right=b + on),
            Segment(p, 3, right=b + on, grip=True),
            Segment(p, 8, right=b + on + up, grip=True),
        ]
        if p == "U":
            segs.append(Segment(p, 5, right=b + on + up, grip=True))
        else:
            segs.append(Segment(p, 12, right=dest + on + up, grip=True))
        return segs + [
            Segment(p, 8, right=dest + on, grip=True),
            Segment(p, 2, right=dest + on),
            Segment(p, 6, right=dest + above),
            Segment(p, 12, right=park),
        ]
    if p == "K":
        z = b[2] - HALF_H + cfg.push_h
        y0 = b[1] + HALF_W + GLOVE_R
        return [
            Segment(p, 12, right=np.array([b[0], y0 + 0.02, z + 0.05])),
            Segment(p, 6, right=np.array([b[0], y0 + 0.005, z])),
            Segment(p, 12, right=np.array([b[0], y0 - cfg.push_m, z])),
            Segment(p, 6, right=np.array([b[0], y0 - cfg.push_m + 0.02, z + 0.05])),
            Segment(p, 12, right=park),
        ]
    raise ValueError(f"unknown primitive {p!r}; primitives are R, U, K, L")


# -- running them --------------------------------------------------------------------------------
class Teacher:
    """Runs the scripted actions in a `Hoap3Env` and records what the robot senses."""

    def __init__(self, env: Hoap3Env | None = None, cfg: TeacherConfig = TeacherConfig()):
        self.env = env or Hoap3Env()
        self.cfg = cfg
        self.ik = HandIK(self.env.scene)
        home = self.env.home_arm
        self.home_hands = {a: self.ik.hand_pos(home, a) for a in ("right", "left")}

    def run(self, action: str, mode: str = "self", offset_cm: float = 0.0,
            view_deg: float = 0.0, seed: int | None = None) -> Episode:
        """One action from home and back; `seed` seeds the env's sensor and actuator noise
        for this run (default: the env's own seed)."""
        if action not in ACTIONS:
            raise ValueError(f"unknown action {action!r}; actions are {', '.join(ACTIONS)}")
        env = self.env
        obs = env.reset(offset_cm=offset_cm, view_deg=view_deg, mode=mode, seed=seed)
        ep = Episode(action, mode, float(offset_cm), float(view_deg))
        ep.add(env, obs, "H")
        for _ in range(HOLD_STEPS - 1):
            ep.add(env, env.step(), "H")
        for p in action:
            block = env.block_pose()
            if mode == "self":
                self._robot(robot_primitive(self.cfg, p, block, self.home_hands["right"]), ep)
            else:
                park = env.glove_world(GLOVE_PARK)
                self._demo(demo_primitive(self.cfg, p, block, park), ep)
        for _ in range(HOLD_STEPS):
            ep.add(env, env.step(), "H")
        return ep

    def _robot(self, segs: list[Segment], ep: Episode) -> None:
        env, home = self.env, self.env.home_arm
        for seg in segs:
            q0 = env.arm_target.copy()
            if seg.right is None:
                for s in min_jerk(seg.steps):
                    ep.add(env, env.step(q0 + s * (home - q0)), seg.primitive)
                continue
            p0 = {a: self.ik.hand_pos(q0, a) for a in ("right", "left")}
            goal = {"right": seg.right, "left": seg.left}
            q = q0
            for s in min_jerk(seg.steps):
                for a in ("right", "left"):
                    q, _ = self.ik.solve(a, p0[a] + s * (goal[a] - p0[a]), q, home)
                ep.add(env, env.step(q), seg.primitive)

    def _demo(self, segs: list[Segment], ep: Episode) -> None:
        for seg in segs:
            for obs in demo_segment(self.env, seg):
                ep.add(self.env, obs, seg.primitive)


def demo_segment(env: Hoap3Env, seg: Segment):
    """The demonstrator's glove along one segment, a control step at a time (minimum jerk from
    where it is); yields each step's observation."""
    p0 = env.glove_target.copy()
    for s in min_jerk(seg.steps):
        yield env.step(glove_target=p0 + s * (seg.right - p0), glove_grip=seg.grip)
