"""Primitive classifier (docs/design.md): names an arm trajectory RK, RL, UK, UL or X.

Arie et al. (2011) labelled each initial state's imagery by hand (Fig 12, 14); this automates it.
An imagery's proprioceptive trajectory P (T, 8) is split into its two halves at the step,
between 35% and 65% of its active part, where the arms come closest to home (every taught action
passes home between its primitives). Each half is turned into both hands' positions by forward
kinematics, resampled to `points` steps and centred on its own mean (so that where the block
stood does not matter, only how the hands moved), and compared with the teaching templates of
the same half: R or U for the first, K or L for the second, each the mean over the robot's own
teaching sequences that contain it. The nearest template names the half unless its RMS distance
exceeds `reject`, in which case the whole label is X (distorted).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robots.demos import Demo
from robots.ik import HandIK
from robots.model import SceneModel, unscale
from runio.checks import build, is_real

FIRST, SECOND = ("R", "U"), ("K", "L")


@dataclass(frozen=True)
class ClassifierConfig:
    points: int = 24
    reject: float = 0.012    # RMS hand-position distance (m)
    still: float = 0.02      # a step is "at home" within this distance (scaled joint units)


def _resample(x: np.ndarray, n: int) -> np.ndarray:
    src = np.linspace(0, 1, len(x))
    dst = np.linspace(0, 1, n)
    return np.stack([np.interp(dst, src, x[:, j]) for j in range(x.shape[1])], 1)


def split_points(P: np.ndarray, home: np.ndarray, still: float) -> tuple[int, int, int] | None:
    """(a, mid, b): where an action's active part starts, where the arms pass home between its
    two primitives, and where it ends (exclusive); None if the arms hardly leave home."""
    d = np.linalg.norm(P - home, axis=1) / np.sqrt(P.shape[1])
    active = np.nonzero(d > still)[0]
    if len(active) < 4:
        return None
    a, b = int(active[0]), int(active[-1]) + 1
    lo, hi = a + int(0.35 * (b - a)), a + int(0.65 * (b - a))
    return a, lo + int(np.argmin(d[lo:hi + 1])), b


def split(P: np.ndarray, home: np.ndarray, still: float) -> tuple[np.ndarray, np.ndarray]:
    """The two halves of an action's active part (from leaving home to coming back)."""
    pts = split_points(P, home, still)
    if pts is None:
        return P[:2], P[-2:]
    a, mid, b = pts
    return P[a:mid + 1], P[mid:b]


class _HandFK:
    def __init__(self):
        scene = SceneModel.load()
        self.ik, self.range = HandIK(scene), scene.arm_range

    def __call__(self, P: np.ndarray) -> np.ndarray:
        q = unscale(P, self.range)
        return np.array([np.concatenate([self.ik.hand_pos(x, "right"), self.ik.hand_pos(x, "left")])
                         for x in q])


_FK: _HandFK | None = None


def features(half: np.ndarray, points: int) -> np.ndarray:
    """Both hands' positions along one half, resampled and centred: (points, 6) in metres."""
    global _FK
    if _FK is None:
        _FK = _HandFK()
    x = _resample(half, points)
    h = _FK(np.clip(x, 0, 1))
    return h - h.mean(0)


class PrimitiveClassifier:
    def __init__(self, templates: dict[str, np.ndarray], home: np.ndarray,
                 cfg: ClassifierConfig = ClassifierConfig()):
        self.templates, self.home, self.cfg = templates, home, cfg

    @classmethod
    def from_demos(cls, demos: list[Demo], cfg: ClassifierConfig = ClassifierConfig(),
                   ) -> PrimitiveClassifier:
        """Templates from the robot's own teaching sequences (demonstrator ones carry no P)."""
        own = [d for d in demos if d.mode == "self"]
        if not own:
            raise ValueError("the classifier needs at least one self-mode teaching sequence")
        home = np.mean([d.P[0] for d in own], axis=0)
        halves: dict[str, list[np.ndarray]] = {p: [] for p in FIRST + SECOND}
        for d in own:
            h1, h2 = split(d.P, home, cfg.still)
            halves[d.action[0]].append(features(h1, cfg.points))
            halves[d.action[1]].append(features(h2, cfg.points))
        templates = {p: np.mean(v, axis=0) for p, v in halves.items() if v}
        return cls(templates, home, cfg)

    def distances(self, P: np.ndarray) -> dict[str, float]:
        h1, h2 = split(np.asarray(P, float), self.home, self.cfg.still)
        out = {}
        for half, names in ((h1, FIRST), (h2, SECOND)):
            x = features(half, self.cfg.points)
            for p in names:
                if p in self.templates:
                    out[p] = float(np.sqrt(np.mean((x - self.templates[p]) ** 2)))
        return out

    def __call__(self, P: np.ndarray) -> str:
        d = self.distances(P)
        label = ""
        for names in (FIRST, SECOND):
            known = [p for p in names if p in d]
            best = min(known, key=d.get)
            if d[best] > self.cfg.reject:
                return "X"
            label += best
        return label

    def state(self) -> dict:
        return {"templates": {k: v.tolist() for k, v in self.templates.items()},
                "home": self.home.tolist(), "cfg": self.cfg.__dict__}

    @staticmethod
    def state_problems(s: dict) -> list[str]:
        """What is wrong with a saved `state()` (a checkpoint's 'classifier')."""
        p: list[str] = []
        cfg = build(ClassifierConfig, s.get("cfg"), "classifier.cfg", p, complete=True)
        if not 2 <= cfg.points <= 1000 or not cfg.reject > 0 or not cfg.still > 0:
            p.append(f"classifier.cfg: points must be in 2..1000, reject and still > 0, got "
                     f"{cfg.points}, {cfg.reject}, {cfg.still}")
            return p
        t = s.get("templates")
        if not isinstance(t, dict) or not set(t) <= set(FIRST + SECOND) or \
                not any(k in t for k in FIRST) or not any(k in t for k in SECOND):
            p.append(f"classifier.templates must map primitives of {FIRST} and {SECOND} to "
                     "hand courses")
        else:
            for k, v in t.items():
                a = np.asarray(v, dtype=object)
                if a.shape != (cfg.points, 6) or not all(is_real(x) for x in a.ravel()):
                    p.append(f"classifier.templates.{k} must be cfg.points ({cfg.points}) x 6 "
                             "finite numbers")
        home = np.asarray(s.get("home", []), dtype=object)
        if home.shape != (8,) or not all(is_real(x) for x in home.ravel()):
            p.append("classifier.home must be 8 finite numbers")
        return p

    @classmethod
    def from_state(cls, s: dict) -> PrimitiveClassifier:
        return cls({k: np.asarray(v) for k, v in s["templates"].items()}, np.asarray(s["home"]),
                   ClassifierConfig(**s["cfg"]))
