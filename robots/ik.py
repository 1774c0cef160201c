"""Damped least-squares inverse kinematics of one HOAP-3 hand (position only).

dq = J^T (J J^T + lambda^2 I)^-1 e + (I - J^+ J) k (q_rest - q), iterated on a kinematics-only
copy of the state, clamped to the joint limits. The null-space pull toward a rest posture picks
one of the 4-DOF arm's many solutions for a 3-D hand position, so that neighbouring targets give
neighbouring joint angles (smooth teaching trajectories).
"""

from __future__ import annotations

import mujoco
import numpy as np

from robots.model import HAND_SITES, SceneModel


class HandIK:
    def __init__(self, scene: SceneModel, damping: float = 0.02, rest_gain: float = 0.05):
        self.scene = scene
        self.m = scene.model
        self.d = mujoco.MjData(self.m)
        self.damping = damping
        self.rest_gain = rest_gain
        self._jac = np.zeros((3, self.m.nv))
        self._sites = {arm: scene.id(mujoco.mjtObj.mjOBJ_SITE, s) for arm, s in HAND_SITES.items()}

    def _cols(self, arm: str) -> slice:
        return slice(0, 4) if arm == "right" else slice(4, 8)

    def hand_pos(self, q8: np.ndarray, arm: str) -> np.ndarray:
        self.d.qpos[self.scene.arm_qpos] = q8
        mujoco.mj_kinematics(self.m, self.d)
        return self.d.site_xpos[self._sites[arm]].copy()

    def solve(self, arm: str, target: np.ndarray, q8: np.ndarray, rest8: np.ndarray,
              iters: int = 60, tol: float = 5e-4) -> tuple[np.ndarray, float]:
        """Joint angles (8) with `arm`'s hand site at `target`; the other arm is left as in q8.

        Returns the solution and its remaining position error (m), so callers can tell an
        unreachable target from a reached one.
        """
        cols = self._cols(arm)
        dadr = self.scene.arm_dof[cols]
        lo, hi = self.scene.arm_range[cols].T
        q = np.array(q8, dtype=float)
        site = self._sites[arm]
        err = np.inf
        for _ in range(iters):
            self.d.qpos[self.scene.arm_qpos] = q
            mujoco.mj_kinematics(self.m, self.d)
            mujoco.mj_comPos(self.m, self.d)
            e = np.asarray(target) - self.d.site_xpos[site]
            err = float(np.linalg.norm(e))
            if err < tol:
                break
            mujoco.mj_jacSite(self.m, self.d, self._jac, None, site)
            J = self._jac[:, dadr]
            JJt = J @ J.T + self.damping**2 * np.eye(3)
            Jpinv = J.T @ np.linalg.solve(JJt, np.eye(3))
            null = (np.eye(4) - Jpinv @ J) @ (self.rest_gain * (rest8[cols] - q[cols]))
            q[cols] = np.clip(q[cols] + Jpinv @ e + null, lo, hi)
        return q, err
