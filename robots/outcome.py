"""What an action did to the block, judged from the block's pose alone (never from the network).

The four primitives of Arie et al. (2011) Fig 9 as predicates on the block trajectory:

- R (moved right): while upright and not lifted, the block was at least `right_m` to the right
  (-y) of where it started;
- U (lifted): the block rose at least `lift_m` above its start;
- K (knocked over): at the end the block is tilted more than `tilt_deg`;
- L (ended left): at the end the block stands upright on the bench in the left region
  y >= `left_y`.

`judge` names the first half (R or U) and the second half (K or L), "?" where neither holds, and
the same check serves teacher demonstrations, regenerated actions and executed plans.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ACTIONS = ("RK", "RL", "UK", "UL")
PRIMITIVES = ("R", "U", "K", "L")


@dataclass(frozen=True)
class OutcomeConfig:
    right_m: float = 0.015
    lift_m: float = 0.03
    tilt_deg: float = 60.0
    upright_deg: float = 20.0
    left_y: float = 0.05
    bench_z: float = 0.38
    height_m: float = 0.08


def tilt_deg(quat: np.ndarray) -> np.ndarray:
    """Angle (deg) between the block's z axis and the world's z axis, for (..., 4) w-x-y-z quats."""
    w, x, y, z = np.moveaxis(np.asarray(quat, float), -1, 0)
    cos = 1 - 2 * (x * x + y * y)
    return np.degrees(np.arccos(np.clip(cos, -1, 1)))


@dataclass(frozen=True)
class Outcome:
    label: str              # e.g. "RK"; "?" marks a half in which no primitive was seen
    first: str
    second: str
    max_right_m: float
    max_lift_m: float
    final_tilt_deg: float
    final_y: float

    def ok(self, action: str) -> bool:
        return self.label == action


def _trajectory(block) -> np.ndarray:
    """A (T>=2, 7) block pose trajectory (position, w-x-y-z quaternion) as floats, or why not."""
    block = np.asarray(block, float)
    if block.ndim != 2 or block.shape[1] != 7 or len(block) < 2:
        raise ValueError(f"block trajectory must be (T>=2, 7), got {block.shape}")
    return block


def judge(block: np.ndarray, cfg: OutcomeConfig = OutcomeConfig()) -> Outcome:
    """Judge a (T, 7) block pose trajectory (position, w-x-y-z quaternion)."""
    block = _trajectory(block)
    pos, quat = block[:, :3], block[:, 3:]
    tilt = tilt_deg(quat)
    lift = pos[:, 2] - pos[0, 2]
    upright = tilt < cfg.upright_deg
    right = np.where(upright & (lift < cfg.lift_m / 2), pos[0, 1] - pos[:, 1], 0.0)
    first = "U" if lift.max() >= cfg.lift_m else "R" if right.max() >= cfg.right_m else "?"
    on_bench = abs(pos[-1, 2] - (cfg.bench_z + cfg.height_m / 2)) < 0.01
    if tilt[-1] > cfg.tilt_deg:
        second = "K"
    elif upright[-1] and on_bench and pos[-1, 1] >= cfg.left_y:
        second = "L"
    else:
        second = "?"
    return Outcome(label=first + second, first=first, second=second,
                   max_right_m=float(right.max()), max_lift_m=float(lift.max()),
                   final_tilt_deg=float(tilt[-1]), final_y=float(pos[-1, 1]))


def peak_step(block: np.ndarray, first: str) -> int:
    """The step of a (T, 7) block pose trajectory at which its first half's primitive peaked:
    for R the block lay farthest right (least y), for U highest (greatest z); the first such
    step. `mtrnn.practice` teaches a kept run from there on."""
    block = _trajectory(block)
    if first == "R":
        return int(np.argmin(block[:, 1]))
    if first == "U":
        return int(np.argmax(block[:, 2]))
    raise ValueError(f"a first half is R or U, got {first!r}")


def clearance(outcome: Outcome, cfg: OutcomeConfig | None = None) -> float:
    """By how much (m) `outcome` passed `judge`'s check on its worse half: R's carry, U's lift
    or L's final place beyond `cfg`'s thresholds (K, a tilt, has none: +inf; a "?" half passed
    nothing: -inf). `mtrnn.practice` reports it for each run and keeps runs by `clears`."""
    cfg = cfg or OutcomeConfig()
    by = {"R": outcome.max_right_m - cfg.right_m, "U": outcome.max_lift_m - cfg.lift_m,
          "L": outcome.final_y - cfg.left_y, "K": np.inf}
    return float(min(by.get(outcome.first, -np.inf), by.get(outcome.second, -np.inf)))


def clears(outcome: Outcome, margin_m: float, cfg: OutcomeConfig | None = None) -> bool:
    """Whether each half of `outcome` passed `judge`'s check by `margin_m` (`clearance`); margin
    0 is the check itself (`mtrnn.practice` keeps only such runs)."""
    return clearance(outcome, cfg) >= margin_m
