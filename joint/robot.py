"""The robot in the joint-action loop: its vision feeds the fields, its AEHA decides, its
motor system carries out the winner (Erlhagen 2014 Sec 4-5; Silva 2016 Sec 2, 5).

Every 50 ms step the robot (1) turns what it sees into field inputs: the partner's hand
action into AOL_hand, the face into the action-unit fields, the parts in each workspace into
OML (a place it cannot see gets no input, so memory answers; a place seen empty erases), the
construction into CSGL_done; (2) reads the winner of AEHA. A winner that holds for `hold_s` is
a decision: the robot says it, then moves; a different winner aborts it (Erlhagen 2014 Sec 5.1: the
nut is not handed over once the partner puts the wheel back), and so does a bump that loses its
support. At the end the act changes the world and its condition of satisfaction inhibits the
population for `cos_s`, so the field is free for the next decision (as the CoS of Sandamirskaya's
elementary behaviours). An act that achieves a sub-goal on the robot's side (attach, insert,
receive) satisfies every act towards that sub-goal, so a request or a pointing gesture for the
same part is inhibited too, and a received part ends the partner's simulated hand-over (ASHA).
The inferred emotion sets the tempo: speech and movement times scale with it
(Silva 2016 Exp 4: slower for a fearful partner, faster for a happy one).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from dnf.architecture import Architecture
from joint.partner import Partner
from joint.world import PARTS, World

# the acts that achieve a sub-goal on the robot's side, and every act towards one
ACHIEVES = ("attach", "insert", "receive")
TOWARDS = ACHIEVES + ("request", "point")
NAMES = {"wheel": "wheel", "nut": "nut", "col1": "first column", "col2": "second column",
         "col3": "third column", "col4": "fourth column", "top": "top floor"}


@dataclass
class TempoConfig:
    move: float = 1.0      # factor on movement times
    speech: float = 1.0    # factor on speaking times (a fearful partner gets more explanation)


def _tempi() -> dict[str, TempoConfig]:
    return {"neutral": TempoConfig(), "happiness": TempoConfig(0.6, 0.6),
            "fear": TempoConfig(1.4, 1.6), "sadness": TempoConfig(1.2, 1.3),
            "anger": TempoConfig(), "surprise": TempoConfig(), "disgust": TempoConfig()}


def _move_s() -> dict[str, float]:
    return {"attach": 5.0, "insert": 5.0, "give": 5.0, "receive": 5.0, "request": 1.5,
            "point": 1.5, "warn": 1.0, "order": 1.0}


def _speech() -> dict[str, str]:
    return {"attach": "I am going to attach the {part}.",
            "insert": "I am going to plug in the {part}.",
            "give": "I am going to give you the {part}.",
            "receive": "I will take the {part} and attach it on my side.",
            "request": "Please give me the {part}.",
            "point": "Look, the {part} is there.",
            "warn": "Careful: {error}.",
            "order": "That was a mistake: {error}. Please undo it."}


@dataclass
class RobotConfig:
    hold_s: float = 0.25       # a winner must hold this long to count as a decision
    speech_s: float = 1.5      # time to say a decision (before moving), times the tempo
    move_s: dict[str, float] = field(default_factory=_move_s)   # by action verb
    cos_s: float = 3.0         # inhibition after an act is done
    cos: float = 1.5           # inhibition on it once done
    vision: float = 1.3        # input of a thing seen
    erase: float = 1.5         # inhibition of a place seen empty
    resting_face: float = 1.1  # constant input to AEFA.neutral
    tempo: dict[str, TempoConfig] = field(default_factory=_tempi)
    speech: dict[str, str] = field(default_factory=_speech)

    def validate(self) -> list[str]:
        p = []
        verbs = ("attach", "insert", "give", "receive", "request", "point", "warn", "order")
        for v in verbs:
            if v not in self.move_s:
                p.append(f"robot.move_s: missing {v!r}")
            if v not in self.speech:
                p.append(f"robot.speech: missing {v!r}")
        for k in ("hold_s", "speech_s", "cos_s", "cos", "vision", "erase", "resting_face"):
            if getattr(self, k) < 0:
                p.append(f"robot.{k} must be >= 0, got {getattr(self, k)}")
        for v, t in self.move_s.items():
            if not t > 0:
                p.append(f"robot.move_s.{v} must be > 0 (seconds), got {t}")
        for emotion, tempo in self.tempo.items():
            for k in ("move", "speech"):
                if not getattr(tempo, k) > 0:
                    p.append(f"robot.tempo.{emotion}.{k} must be > 0, got {getattr(tempo, k)}")
        return p


def verb_part(action: str) -> tuple[str, str | None]:
    verb, _, part = action.partition("_")
    return verb, (part if part in PARTS else None)


class Robot:
    def __init__(self, arch: Architecture, world: World, partner: Partner, cfg: RobotConfig):
        self.arch, self.world, self.partner, self.cfg = arch, world, partner, cfg
        self.decisions: list[dict] = []
        self.done: list[dict] = []
        self.errors: list[dict] = []
        self.expressions: list[dict] = []
        self.emotions: list[dict] = []
        self.expression: str | None = None
        self.emotion: str | None = None
        self.action: str | None = None      # the act decided / under way
        self.phase = ""                     # speaking | moving | waiting
        self.t_phase = 0.0
        self.candidate: tuple[str | None, float] = (None, 0.0)
        self.cos_until: dict[str, float] = {}
        self._errs_active: set[str] = set()
        self.au_field = {a: f.name for f in arch.cfg.fields if f.name.startswith("AOL_")
                         for a in f.populations}      # which AOL field shows each action unit
        self.subgoals = arch.cfg.field("CSGL_done").populations
        self.acts = set(arch.cfg.field("AEHA").populations)

    # -- perception ---------------------------------------------------------------------------
    def perceive(self, t: float) -> None:
        c, want = self.cfg, {}
        hand = self.partner.hand_population(t)
        if hand:
            want["hand"] = (f"AOL_hand.{hand}", c.vision)
        aus = self.partner.aus
        if aus is not None:
            want["face"] = ("AOL_face.face_detected", c.vision)
            for a in aus:
                want[f"au.{a}"] = (f"{self.au_field[a]}.{a}", c.vision)
        for side, fld in (("robot", "OML_robot"), ("partner", "OML_partner")):
            for part in PARTS:
                s = self.world.seen(side, part)
                if s is not None:
                    want[f"{fld}.{part}"] = (f"{fld}.{part}", c.vision if s else -c.erase)
        for sg in self.subgoals:
            want[f"done.{sg}"] = (f"CSGL_done.{sg}",
                                  c.vision if sg in self.world.achieved else -c.erase)
        want["resting_face"] = ("AEFA.neutral", c.resting_face)
        for a, until in self.cos_until.items():
            if t < until:
                want[f"cos.{a}"] = (f"AEHA.{a}", -c.cos)
                verb, part = verb_part(a)
                if verb in ACHIEVES:         # the sub-goal is satisfied: every act towards it
                    for v in TOWARDS:        # is, and a hand-over's end is the partner's too
                        if f"{v}_{part}" in self.acts and v != verb:
                            want[f"cos.{v}_{part}"] = (f"AEHA.{v}_{part}", -c.cos)
                    if verb == "receive":
                        want[f"cos.partner.{a}"] = (f"ASHA.handover_{part}", -c.cos)
        self.arch.apply_inputs(want)

    # -- decision and action ------------------------------------------------------------------
    def tempo(self) -> TempoConfig:
        return self.cfg.tempo.get(self.emotion or "neutral", TempoConfig())

    def error_text(self) -> str:
        a = self.arch
        for fld, say in (("EML_execution", "the {x} went in before its turn"),
                         ("EML_intention", "{x} is not the next step"),
                         ("EML_means", "that is not the grip for {x}")):
            act = a.active(fld)
            if act:
                x = act[0]
                verb, _, part = x.partition("_")
                if fld == "EML_execution":
                    x = NAMES.get(x.split("_")[0], x)
                elif fld == "EML_means":
                    x = f"the {NAMES.get(part, part)}"
                else:
                    x = f"to {verb.replace('give', 'hand over')} the {NAMES.get(part, part)}" \
                        if part else x.replace("_", " ")
                return say.format(x=x)
        return "something is wrong"

    def speech(self, action: str) -> str:
        verb, part = verb_part(action)
        text = self.cfg.speech[verb].format(part=NAMES.get(part or "", part or ""),
                                            error=self.error_text())
        if verb == "point" and self.arch.active("EML_intention"):
            text = f"I already have the {NAMES[part]} on my side; {text[0].lower()}{text[1:]}"
        return text

    def act(self, t: float) -> None:
        a = self.arch
        self._watch(t)
        w = a.winner("AEHA")
        if w is not None and t < self.cos_until.get(w, -1.0):
            w = None                         # a done act's bump, being inhibited away
        cand, since = self.candidate
        if w != cand:
            self.candidate = (w, t)
        elif w is not None and w != self.action and t - since >= self.cfg.hold_s - 1e-9:
            self._decide(w, t)
        if self.action is None:
            return
        if cand is None and w is None and t - since >= self.cfg.hold_s - 1e-9:
            self.done.append({"t": round(t, 2), "action": self.action, "ok": False,
                              "aborted": "lost its support"})
            self.action, self.phase = None, ""
            return
        tp = self.tempo()
        verb, part = verb_part(self.action)
        if self.phase == "speaking" and t >= self.t_phase:
            self.phase, self.t_phase = "moving", t + self.cfg.move_s[verb] * tp.move
        elif self.phase == "moving" and t >= self.t_phase:
            self.phase = "waiting"
        if self.phase == "waiting":
            self._complete(verb, part, t)

    def _decide(self, action: str, t: float) -> None:
        aborted = self.action
        self.action, self.phase = action, "speaking"
        self.t_phase = t + self.cfg.speech_s * self.tempo().speech
        d = {"t": round(t, 2), "action": action, "speech": self.speech(action),
             "expression": self.expression, "emotion": self.emotion}
        if aborted:
            d["aborted"] = aborted
        self.decisions.append(d)

    def _complete(self, verb: str, part: str | None, t: float) -> None:
        w, p = self.world, self.partner
        if verb in ("attach", "insert"):
            ok = w.robot_attaches(part, t)
        elif verb == "give":
            ok = w.robot_gives(part)
            if ok and p.wants_piece():
                p.end_hand(t)
        elif verb == "receive":
            if p.offering() != part:
                return                       # hand held out until the partner hands it over
            ok = w.robot_receives(part, t)
            p.end_hand(t)
        else:
            ok = True                        # requests, gestures, warnings: said and shown
        self.done.append({"t": round(t, 2), "action": self.action, "ok": ok})
        self.cos_until[self.action] = t + self.cfg.cos_s
        self.action, self.phase = None, ""

    def _watch(self, t: float) -> None:
        a = self.arch
        face = a.winner("AEFA")
        if face != self.expression:
            self.expression = face
            self.expressions.append({"t": round(t, 2), "expression": face})
        emo = a.winner("ESL")
        if emo != self.emotion:
            self.emotion = emo
            self.emotions.append({"t": round(t, 2), "emotion": emo})
        now = set()
        for fld, kind in (("EML_intention", "intention"), ("EML_means", "means"),
                          ("EML_execution", "execution")):
            for x in a.active(fld):
                key = f"{kind}:{x}"
                now.add(key)
                if key not in self._errs_active:
                    self.errors.append({"t": round(t, 2), "kind": kind, "what": x})
        self._errs_active = now
