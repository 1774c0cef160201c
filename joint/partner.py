"""The scripted partner: a list of steps whose actions reach the robot as observation events.

Each step waits for its trigger, then starts; hand actions occupy the partner's hand until they
end, face and occluder steps take no time. Triggers:

- `at: t`                    at scenario time t (s);
- `after: previous`          when the step before has ended (the default);
- `after: started`           when the step before has started (e.g. a face during a grip);
- `after: decided:ACTION`    when the robot has decided ACTION (an AEHA population);
- `after: done:ACTION`       when the robot has carried ACTION out;
- `after: expressed:FACE`    when the robot's face (AEFA) shows FACE;
- `after: achieved:SUBGOAL`  when the construction has SUBGOAL;

plus `delay` seconds. Robot events count from the moment the step before started. A hand
action waits for the hand to be free, unless it has `interrupt: true`: then it ends the one
under way, which has no effect (a grip for inserting ends without the insertion: Silva 2016
Exp 2-2's partner heeding the warning).

Hand actions (`do`), each shown to the robot's vision as the AOL_hand population in brackets:

- `insert PART`: grip from above [above_PART] for `duration`, then attach it on the partner's
  side (or plug a column, place the top) — whether or not the plan allows it;
- `handover PART`: side grip [side_PART], held out until the robot takes it (or `duration`);
- `grip_above PART` / `grip_side PART`: the grip alone, for `duration`;
- `place_back PART`: put the held part back [place_back];
- `reach PART`: a reach towards the part, the grip not yet seen [reach]; ends without effect
  (a grip step usually follows);
- `reach_hidden PART`: reach behind the occluder [reach]: the robot never sees the grip; at
  the end the hidden part is attached as with insert (Erlhagen 2014 Sec 5.2);
- `hold_out_hand`: ask the robot for a piece [hold_out_hand] until it gives one;
- `remove PART`: take an attached part off the construction [remove];
- `hesitate`: no object-directed action for `duration` [idle];
- `face` with `aus` (e.g. [AU4, AU5]; [] is a neutral face; movements head_high, hand_low);
- `occlude` with `parts`: put a box in front of those parts in the partner's workspace.

When the hand has been free for `idle_after` s the partner counts as idle [idle] as well.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from joint.world import PARTS, SUBGOALS, World

HAND = ("insert", "handover", "grip_above", "grip_side", "place_back", "reach", "reach_hidden",
        "hold_out_hand", "remove", "hesitate")
INSTANT = ("face", "occlude")
NEEDS_PART = ("insert", "handover", "grip_above", "grip_side", "place_back", "reach",
              "reach_hidden", "remove")
AUS = ("AU1", "AU2", "AU4", "AU5", "AU7", "AU9", "AU12", "AU15", "AU20", "AU25", "AU26",
       "head_high", "hand_low")
DEFAULT_S = {"insert": 4.0, "handover": 30.0, "grip_above": 2.0, "grip_side": 2.0,
             "place_back": 1.0, "reach": 1.5, "reach_hidden": 4.0, "hold_out_hand": 30.0,
             "remove": 1.5, "hesitate": 3.0}
TRIGGERS = ("previous", "started", "decided", "done", "expressed", "achieved")
# what the robot's vision shows of each hand action (an AOL_hand population; {part} filled in)
SEEN_AS = {"insert": "above_{part}", "grip_above": "above_{part}", "handover": "side_{part}",
           "grip_side": "side_{part}", "place_back": "place_back", "reach": "reach",
           "reach_hidden": "reach", "hold_out_hand": "hold_out_hand", "remove": "remove",
           "hesitate": "idle"}


@dataclass
class StepConfig:
    do: str = ""
    part: str = ""
    at: float | None = None
    after: str = "previous"
    delay: float = 0.0
    duration: float | None = None       # None: the action's usual time (DEFAULT_S)
    aus: list[str] = field(default_factory=list)
    parts: list[str] = field(default_factory=list)
    interrupt: bool = False
    note: str = ""

    def validate(self, where: str, actions: list[str], faces: list[str]) -> list[str]:
        p = []
        if self.do not in HAND + INSTANT:
            p.append(f"{where}: unknown do {self.do!r}; known {', '.join(HAND + INSTANT)}")
        if self.do in NEEDS_PART and self.part not in PARTS:
            p.append(f"{where}: {self.do} needs a part, one of {', '.join(PARTS)} "
                     f"(got {self.part!r})")
        for a in self.aus:
            if a not in AUS:
                p.append(f"{where}: unknown action unit {a!r}; known {', '.join(AUS)}")
        for q in self.parts:
            if q not in PARTS:
                p.append(f"{where}: unknown part {q!r} to occlude")
        kind, _, arg = self.after.partition(":")
        if kind not in TRIGGERS:
            p.append(f"{where}: unknown trigger after={self.after!r}; known "
                     f"{', '.join(TRIGGERS)}")
        elif kind in ("decided", "done") and arg not in actions:
            p.append(f"{where}: after={self.after!r} names no robot action; actions: "
                     f"{', '.join(actions)}")
        elif kind == "expressed" and arg not in faces:
            p.append(f"{where}: after={self.after!r}: faces are {', '.join(faces)}")
        elif kind == "achieved" and arg not in SUBGOALS:
            p.append(f"{where}: after={self.after!r}: sub-goals are {', '.join(SUBGOALS)}")
        if self.duration is not None and self.duration <= 0:
            p.append(f"{where}: duration must be > 0")
        if self.delay < 0:
            p.append(f"{where}: delay must be >= 0")
        if self.at is not None and self.at < 0:
            p.append(f"{where}: at must be >= 0 (seconds), got {self.at}")
        return p


class Partner:
    """Runs the script against the world; `hand_population()` and `aus` are what the robot
    sees, `events` what happened (for the timeline)."""

    def __init__(self, steps: list[StepConfig], world: World, face: list[str] | None = None,
                 idle_after: float = 1.5):
        self.steps, self.world, self.idle_after = list(steps), world, idle_after
        self.i = 0                        # next step to start
        self.current: StepConfig | None = None
        self.t_end = 0.0
        self.prev_start = 0.0
        self.prev_end = 0.0
        self.prev_ended = True
        self.pending_since: float | None = None
        self.hand_free_since = 0.0
        self.aus: list[str] | None = None if face is None else list(face)   # None: no face
        self.events: list[dict] = []

    # -- what the robot sees ------------------------------------------------------------------
    def hand_population(self, t: float) -> str | None:
        s = self.current
        if s is None:
            return "idle" if t - self.hand_free_since >= self.idle_after else None
        return SEEN_AS[s.do].format(part=s.part)

    def offering(self) -> str | None:
        """The part the partner holds out to the robot, if any."""
        s = self.current
        return s.part if s is not None and s.do == "handover" else None

    def wants_piece(self) -> bool:
        return self.current is not None and self.current.do == "hold_out_hand"

    # -- time ---------------------------------------------------------------------------------
    def _triggered(self, s: StepConfig, t: float, robot) -> bool:
        if s.at is not None:
            return t >= s.at
        kind, _, arg = s.after.partition(":")
        if kind == "previous":
            return self.prev_ended and t >= self.prev_end + s.delay
        if kind == "started":
            return t >= self.prev_start + s.delay
        since = self.prev_start
        if kind == "decided":
            ok = any(d["action"] == arg and d["t"] >= since for d in robot.decisions)
        elif kind == "done":
            ok = any(d["action"] == arg and d["t"] >= since for d in robot.done)
        elif kind == "expressed":
            ok = robot.expression == arg
        else:
            ok = arg in self.world.achieved
        if not ok:
            self.pending_since = None
            return False
        if self.pending_since is None:
            self.pending_since = t
        return t >= self.pending_since + s.delay

    def step(self, t: float, robot) -> None:
        s = self.current
        if s is not None and t >= self.t_end:
            self._finish(s, t)
        while self.i < len(self.steps):
            s = self.steps[self.i]
            if s.do in HAND and self.current is not None and not s.interrupt:
                break
            if not self._triggered(s, t, robot):
                break
            if s.do in HAND and self.current is not None:
                self.events.append({"t": round(t, 2), "do": "interrupted",
                                    "part": self.current.part or ""})
                self.end_hand(t)
            self.i += 1
            self.pending_since = None
            self._start(s, t)

    def _start(self, s: StepConfig, t: float) -> None:
        w = self.world
        self.prev_start = t
        self.events.append({"t": round(t, 2), "do": s.do, **({"part": s.part} if s.part else {}),
                            **({"aus": s.aus} if s.do == "face" else {}),
                            **({"note": s.note} if s.note else {})})
        if s.do == "face":
            self.aus = list(s.aus)
        if s.do == "occlude":
            w.occluded |= set(s.parts)
        if s.do in INSTANT:
            self.prev_end, self.prev_ended = t, True
            return
        if s.do in ("handover", "grip_above", "grip_side", "insert"):
            w.partner_picks(s.part)
        self.current, self.prev_ended = s, False
        self.t_end = t + (s.duration if s.duration is not None else DEFAULT_S[s.do])

    def _finish(self, s: StepConfig, t: float) -> None:
        w = self.world
        if s.do in ("insert", "reach_hidden"):
            w.partner_attaches(s.part, t)
        elif s.do == "place_back":
            w.partner_puts_back(s.part)
        elif s.do == "remove":
            w.partner_removes(s.part, t)
        self.end_hand(t)

    def end_hand(self, t: float) -> None:
        self.current, self.prev_ended = None, True
        self.prev_end = self.hand_free_since = t

    def finished(self) -> bool:
        return self.i >= len(self.steps) and self.current is None

