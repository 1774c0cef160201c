"""The demonstrator acting one control step at a time, so that a watcher can react while it acts.

The scripts are the teacher's (`robots.teacher.demo_primitive`: the glove grips the block from
the top for R, U, L and pushes its left face, high, for K), run segment by segment from the block
pose at each primitive's start, exactly as `Teacher.run` records them. A demonstrator can do a
whole action (`begin("UL")`), only its first primitive (`begin("U")`, then hand over), and can
be stopped mid-way (`stop()`: a held block is set down where it is and let go, and the glove
goes back to its park).
"""

from __future__ import annotations

from collections.abc import Iterator

from robots.env import BLOCK_HOME, GLOVE_PARK, Hoap3Env, Observation
from robots.outcome import PRIMITIVES
from robots.teacher import (
    GLOVE_R,
    HALF_H,
    HOLD_STEPS,
    Segment,
    TeacherConfig,
    demo_primitive,
    demo_segment,
)

RETREAT_STEPS = 10     # control steps for the glove's way back to its park after a stop


class Demonstrator:
    def __init__(self, env: Hoap3Env, cfg: TeacherConfig | None = None):
        self.env, self.cfg = env, cfg or TeacherConfig()
        self._steps: Iterator | None = None
        self.label = "H"             # the primitive of the last step (H: still)
        self.stopped = False
        self.done = True

    def begin(self, primitives: str, hold: int = HOLD_STEPS) -> None:
        """Start acting out `primitives` (e.g. "RL", or "R" alone), still for `hold` steps
        before (the observation of the reset counting as the first, as in a recording) and
        after; the env must be reset in "other" mode."""
        bad = [p for p in primitives if p not in PRIMITIVES]
        if bad or not primitives:
            raise ValueError(f"primitives must be a string of {', '.join(PRIMITIVES)}, got "
                             f"{primitives!r}")
        if self.env.mode != "other":
            raise ValueError("the demonstrator acts in 'other' mode: reset the env with it")
        self._steps = self._script(primitives, hold)
        self.stopped, self.done = False, False

    def _script(self, primitives: str, hold: int):
        env = self.env
        for _ in range(hold - 1):
            yield env.step(), "H"
        for p in primitives:
            segs = demo_primitive(self.cfg, p, env.block_pose(), env.glove_world(GLOVE_PARK))
            for seg in segs:
                for obs in demo_segment(env, seg):
                    yield obs, seg.primitive
        for _ in range(hold):
            yield env.step(), "H"

    def _retreat(self):
        """Set a held block down where it is (the glove's xy) and let go, lift the glove clear
        and take it to its park."""
        env = self.env
        segs = []
        g = env.glove_target.copy()
        if env.grasping:
            rest = g.copy()
            rest[2] = BLOCK_HOME[2] + HALF_H + GLOVE_R - 0.003
            segs += [Segment("H", 8, right=rest, grip=True), Segment("H", 2, right=rest)]
            g = rest
        segs += [Segment("H", 6, right=g + [0.0, 0.0, 0.05]),
                 Segment("H", RETREAT_STEPS, right=env.glove_world(GLOVE_PARK))]
        for seg in segs:
            for obs in demo_segment(env, seg):
                yield obs, "H"

    def step(self) -> Observation | None:
        """One control step of the script; None once it is over (the world is not stepped)."""
        if self._steps is None:
            return None
        nxt = next(self._steps, None)
        if nxt is None:
            self._steps, self.done = None, True
            return None
        obs, self.label = nxt
        return obs

    def stop(self) -> None:
        """Stop where it is: release the block and take the glove back to its park."""
        if self._steps is not None and not self.stopped:
            self._steps = self._retreat()
            self.stopped = True
