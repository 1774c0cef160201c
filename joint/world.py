"""The toy-vehicle assembly of Erlhagen 2014 (Sec 4) and Silva 2016 (Sec 4) as a small world model.

Parts lie in the robot's or the partner's workspace (counts), may be hidden from the robot (Silva
2016 Exp 1-2: a nut the robot cannot see) or behind an occluder (Erlhagen 2014 Sec 5.2), may be in
the partner's hand, and become sub-goals of the construction when attached. Sub-goals ending in _R
are the robot's side of the platform, _H the partner's; columns 1 and 4 are the robot's to plug, 2
and 3 the partner's (Silva 2016 Sec 5.2), the top the partner's. The world does not enforce the
assembly order: a partner may plug column 3 too early, which is what the robot's error monitoring is
for (Silva 2016 Exp 2-3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

PARTS = ("wheel", "nut", "col1", "col2", "col3", "col4", "top")
SUBGOALS = ("base", "wheel_R", "wheel_H", "nut_R", "nut_H",
            "col1", "col2", "col3", "col4", "top")
LOWER = ("wheel_R", "wheel_H", "nut_R", "nut_H")
ALL = SUBGOALS[1:]
ROBOT_SUBGOAL = {"wheel": "wheel_R", "nut": "nut_R", "col1": "col1", "col4": "col4"}
PARTNER_SUBGOAL = {"wheel": "wheel_H", "nut": "nut_H", "col2": "col2", "col3": "col3",
                   "top": "top"}
SECTIONS = {"lower": LOWER, "all": ALL}
# the assembly plan (Erlhagen 2014 Sec 4; Silva 2016 Sec 5.2's column order): what must be
# done immediately before each sub-goal (joint/plan.py wires it into the architecture; joint/
# learn_plan.py learns it from a demonstration)
PLAN = {"wheel_R": ("base",), "wheel_H": ("base",), "nut_R": ("wheel_R",),
        "nut_H": ("wheel_H",), "col1": ("nut_R", "nut_H"), "col2": ("col1",),
        "col3": ("col2",), "col4": ("col3",), "top": ("col4",)}
# where each sub-goal sits on the base: the wheels and nuts on one side, the middle and top
# sections on the platform across both
PLACES = {"wheel_R": ("R",), "nut_R": ("R",), "wheel_H": ("H",), "nut_H": ("H",),
          "col1": ("R", "H"), "col2": ("R", "H"), "col3": ("R", "H"), "col4": ("R", "H"),
          "top": ("R", "H")}


class WorldError(ValueError):
    pass


@dataclass
class WorldConfig:
    robot: dict[str, int] = field(default_factory=dict)     # part -> count, robot's workspace
    partner: dict[str, int] = field(default_factory=dict)   # part -> count, partner's
    hidden: dict[str, int] = field(default_factory=dict)    # partner's parts the robot can't see
    achieved: list[str] = field(default_factory=lambda: ["base"])
    face: list[str] | None = None   # AUs the partner shows at the start; None: no face tracked

    def validate(self, where: str = "world") -> list[str]:
        p = []
        for side in ("robot", "partner", "hidden"):
            for part, n in getattr(self, side).items():
                if part not in PARTS:
                    p.append(f"{where}.{side}: unknown part {part!r}; parts: {', '.join(PARTS)}")
                if not isinstance(n, int) or isinstance(n, bool) or not 0 <= n <= 100:
                    p.append(f"{where}.{side}.{part}: count must be an integer in 0..100, "
                             f"got {n!r}")
        for s in self.achieved:
            if s not in SUBGOALS:
                p.append(f"{where}.achieved: unknown sub-goal {s!r}; sub-goals: "
                         f"{', '.join(SUBGOALS)}")
        return p


class World:
    def __init__(self, cfg: WorldConfig, plan: dict[str, tuple[str, ...]] | None = None):
        problems = cfg.validate()
        if problems:
            raise WorldError("; ".join(problems))
        self.robot = {p: cfg.robot.get(p, 0) for p in PARTS}
        self.partner = {p: cfg.partner.get(p, 0) for p in PARTS}
        self.hidden = {p: cfg.hidden.get(p, 0) for p in PARTS}
        self.plan = PLAN if plan is None else plan
        self.achieved: set[str] = set(cfg.achieved)
        self.initial = frozenset(cfg.achieved)
        self.occluded: set[str] = set()       # partner's parts behind the occluder
        self.partner_hand: str | None = None  # a part the partner holds (given or picked up)
        self.log: list[dict] = []             # {t, subgoal, by, undone?}

    # -- what the robot's vision reports ----------------------------------------------------
    def seen(self, side: str, part: str) -> bool | None:
        """True / False: the robot sees the part there / sees that it is not there;
        None: it cannot see that place (occluded), so memory has to answer."""
        if side == "robot":
            return self.robot[part] > 0
        if part in self.occluded:
            return None
        return self.partner[part] - self.hidden[part] > 0 or self.partner_hand == part

    # -- changes ------------------------------------------------------------------------------
    def _achieve(self, subgoal: str, by: str, t: float) -> None:
        self.achieved.add(subgoal)
        self.log.append({"t": round(t, 2), "subgoal": subgoal, "by": by})

    def partner_picks(self, part: str) -> bool:
        if self.partner_hand == part:
            return True
        if self.partner[part] > 0:
            self.partner[part] -= 1
            if self.hidden[part] > self.partner[part]:
                self.hidden[part] = self.partner[part]
            self.partner_hand = part
            return True
        return False

    def partner_puts_back(self, part: str) -> None:
        if self.partner_hand == part:
            self.partner_hand = None
            self.partner[part] += 1

    def partner_attaches(self, part: str, t: float) -> bool:
        if part not in PARTNER_SUBGOAL and part not in ROBOT_SUBGOAL:
            return False
        if self.partner_hand == part or self.partner_picks(part):
            self.partner_hand = None
            sg = PARTNER_SUBGOAL.get(part) or ROBOT_SUBGOAL[part]
            self._achieve(sg, "partner", t)
            return True
        return False

    def partner_removes(self, part: str, t: float) -> bool:
        sg = PARTNER_SUBGOAL.get(part) or ROBOT_SUBGOAL.get(part)
        if sg in self.achieved:
            self.achieved.discard(sg)
            self.partner[part] += 1
            self.log.append({"t": round(t, 2), "subgoal": sg, "by": "partner", "undone": True})
            return True
        return False

    def robot_attaches(self, part: str, t: float) -> bool:
        if self.robot[part] > 0 and part in ROBOT_SUBGOAL \
                and ROBOT_SUBGOAL[part] not in self.achieved:
            self.robot[part] -= 1
            self._achieve(ROBOT_SUBGOAL[part], "robot", t)
            return True
        return False

    def robot_gives(self, part: str) -> bool:
        if self.robot[part] > 0 and self.partner_hand is None:
            self.robot[part] -= 1
            self.partner_hand = part
            return True
        return False

    def robot_receives(self, part: str, t: float) -> bool:
        """The partner hands `part` over and the robot attaches it on its side."""
        if self.partner_hand == part and part in ROBOT_SUBGOAL:
            self.partner_hand = None
            self._achieve(ROBOT_SUBGOAL[part], "robot", t)
            return True
        return False

    def complete(self, section: str) -> bool:
        return set(SECTIONS[section]) <= self.achieved

    def order_violations(self) -> list[str]:
        """Sub-goals in the log achieved before their prerequisites (the world's plan)."""
        done, bad = set(self.initial), []
        for e in self.log:
            if e.get("undone"):            # a corrected error no longer counts
                done.discard(e["subgoal"])
                if e["subgoal"] in bad:
                    bad.remove(e["subgoal"])
                continue
            if not set(self.plan.get(e["subgoal"], ())) <= done:
                bad.append(e["subgoal"])
            done.add(e["subgoal"])
        return bad
