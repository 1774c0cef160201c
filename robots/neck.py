"""Neck PID that keeps the red region centred on the retina (Arie et al. 2011 Sec 3.1).

The network never commands the neck: as on the real HOAP-3, a PID controller tracks the red half
of the block. It runs in velocity (incremental) form,

    u_k = u_{k-1} + Kp (e_k - e_{k-1}) + Ki e_k,

on the angular error between the red centroid's ray and the optical axis, so it has no integral
wind-up to reset and holds still while no red is visible.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robots.retina import red_centroid


@dataclass
class NeckPIDConfig:
    # Run at 50 Hz (EnvConfig.neck_hz) the neck servo nearly settles within a period, so the
    # plant is close to an integrator and Ki near 1 is close to dead-beat; Kp damps the rest.
    # Chosen by sweeping the 24 teaching sequences: worst red-centroid error 1.8 cells (Kp 0.6,
    # Ki 0.2 lags 2.5+ cells when the block falls; at 100 Hz the loop oscillates).
    kp: float = 0.5
    ki: float = 0.8


class NeckPID:
    def __init__(self, cfg: NeckPIDConfig, fovy_deg: float, width: int, height: int,
                 neck_range: np.ndarray):
        self.cfg = cfg
        self.width, self.height = width, height
        self.ty = np.tan(np.deg2rad(fovy_deg) / 2)
        self.tx = self.ty * width / height
        self.range = neck_range
        self.reset(np.zeros(2))

    def reset(self, command: np.ndarray) -> None:
        self.u = np.array(command, dtype=float)
        self.e_prev = np.zeros(2)

    def error(self, classes: np.ndarray) -> np.ndarray | None:
        """(pan, tilt) angles (rad) that would centre the red region; None when none is seen."""
        c = red_centroid(classes)
        if c is None:
            return None
        x = (c[0] / self.width * 2 - 1) * self.tx   # right of centre > 0
        y = (c[1] / self.height * 2 - 1) * self.ty  # below centre > 0
        # Pan turns left for positive angles, tilt looks down for positive angles.
        return np.array([-np.arctan(x), np.arctan(y)])

    def update(self, classes: np.ndarray) -> np.ndarray:
        """New neck position command (pan, tilt) in radians."""
        e = self.error(classes)
        if e is None:
            self.e_prev = np.zeros(2)
            return self.u
        self.u = self.u + self.cfg.kp * (e - self.e_prev) + self.cfg.ki * e
        self.u = np.clip(self.u, self.range[:, 0], self.range[:, 1])
        self.e_prev = e
        return self.u
