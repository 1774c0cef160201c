"""Acting in the simulator with a trained MTRNN (Arie et al. 2011 Sec 2.2.1, sensory-guided mode).

Each control step the robot's real P, Vd, Vv are encoded by the TPMs and fed to the network in
self mode (by default mixed with a larger share of its own last prediction, see `FEEDBACK`); the
decoded prediction P_hat(t+1) becomes the arm's next position target (decoded by inverting Eq 1
by default, Eq 2 as an option, see `DECODE`). The outcome is judged from the block's pose by
the world's own check (`robots.outcome.judge`).
"""

from __future__ import annotations

import multiprocessing as mp
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from mtrnn.brain import Brain
from mtrnn.data import action_steps
from mtrnn.ismap import deepest_cell, is_map
from mtrnn.planner import logit
from mtrnn.threads import fork_map, torch_threads
from robots.demos import load_demos
from robots.env import OFFSET_CM, EnvConfig, Hoap3Env
from robots.outcome import ACTIONS, Outcome, judge
from robots.record import DEFAULT_OUT as DEMOS  # the shipped data/demos/
from runio.cli import Parser, between, count, finite, guarded, nonnegative, shares
from tpm.som import SOM

#: Servo-lag lead of the arm target (`execute`); measured: docs/results.md, *Acting defaults*.
LEAD = 0.5
#: Share of the real sensors' codes (P, Vd, Vv) in the input while acting, the rest the
#: network's own prediction; measured: docs/results.md, *Acting defaults*.
FEEDBACK = (0.3, 0.5, 0.2)
#: How the predicted P code becomes a posture: "inverse", the posture whose own Eq-1 code best
#: explains the prediction (`tpm.som.SOM.invert`), or "mean", the paper's Eq 2, whose weighted
#: mean lies inside the map's reference vectors and pulls the farthest reaches inward;
#: measured: docs/results.md, *Acting defaults*.
DECODE = "inverse"
DECODES = ("inverse", "mean")
#: Sensor and actuator noise (std of the scaled readings and targets) of the executed trials.
NOISE = 0.005
#: Block offsets (cm) of the success table (the evaluation's) and of `courses_figure`.
TABLE_OFFSETS = (-2, -1, 0, 1, 2)
FIGURE_OFFSETS = (-2.0, 0.0)


def decode_problems(name: str, decode) -> list[str]:
    """The config check of a decode setting (`DECODE`)."""
    if decode in DECODES:
        return []
    return [f"{name} must be one of {', '.join(DECODES)}, got {decode!r}"]


def decode_posture(som: SOM, code: torch.Tensor, decode: str = DECODE) -> torch.Tensor:
    """The posture (..., 8) a P code (..., units) stands for, read by `decode` (`DECODE`)."""
    return som.decode(code) if decode == "mean" else som.invert(code)


def posture(brain: Brain, y: torch.Tensor, decode: str = DECODE) -> np.ndarray:
    """The scaled posture (..., 8) a prediction y (..., IO units) codes for (`DECODE`); only
    the P group is decoded."""
    return decode_posture(brain.maps["P"], y[..., :brain.sizes[0]].double(), decode).numpy()


def feedback_problems(name: str, feedback) -> list[str]:
    """The config check of a feedback setting: three shares in [0, 1] (P, Vd, Vv)."""
    if len(feedback) == 3 and all(0 <= v <= 1 for v in feedback):
        return []
    return [f"{name} must be three shares in [0, 1] (P, Vd, Vv), got {list(feedback)}"]


@dataclass
class Execution:
    outcome: Outcome
    P: np.ndarray        # (T, 8) the arm's readings the network acted on (with sensor noise)
    P_hat: np.ndarray
    block: np.ndarray
    Vv: np.ndarray
    Vd: np.ndarray       # (T, 2) the neck's readings, as P
    # (T, 8) and (T, 2): the same without the sensor noise, as the teacher's recordings have
    # them (what `mtrnn.practice` keeps of a run)
    P_clean: np.ndarray
    Vd_clean: np.ndarray


@torch.no_grad()
def execute(brain: Brain, is_value: torch.Tensor, env: Hoap3Env, offset_cm: float = 0.0,
            steps: int = 150, seed: int | None = None,
            feedback: tuple[float, float, float] = FEEDBACK,
            lead: float = LEAD, decode: str = DECODE) -> Execution:
    """Act from one IS. `feedback` is, per modality (P, Vd, Vv), the share of the real sensor's
    code in the network's input, the rest being its own prediction: (1, 1, 1) is the paper's
    sensory-guided mode, (0, 0, 0) plays the imagery open-loop on the arms, the default
    `FEEDBACK` keeps the real world in the loop while damping the drift a purely real
    input causes (training mixes 70 % real input, `loop.open_ratio`). The arm target is
    P_hat(t+1) + lead (P_hat(t+1) - P(t)): the position servos lag about a control step behind
    their target, and the network predicts the *measured* posture, so a lead term makes the
    measured posture land on the prediction (lead 0 is the paper's literal rule). `decode` is
    how P_hat is read off the predicted code (`DECODE`; "mean" is the paper's Eq 2).

    It runs on one torch thread: more threads may split a sum differently, and a run's outcome
    can turn on such last-bit differences (measured: the same model's table changed between 1
    and 2 threads), so a seeded run gives the same outcome on any machine."""
    with torch_threads(1):
        return _execute(brain, is_value, env, offset_cm, steps, seed, feedback, lead, decode)


def _execute(brain, is_value, env, offset_cm, steps, seed, feedback, lead, decode) -> Execution:
    obs = env.reset(offset_cm=offset_cm, mode="self", seed=seed)
    actor = Actor(brain, is_value, obs, feedback, decode)
    return _act(env, obs, actor.predict, steps, lead)


class Actor:
    """The network's side of sensory-guided acting, a control step at a time: `predict(obs)`
    mixes the perceived codes with the network's own last prediction (`feedback`), steps the
    MTRNN in self mode and returns the predicted posture P_hat(t+1) (`decode`). The arm target
    is then P_hat + lead (P_hat - P) (`target`).

    `from_step` > 0 starts the intention part-way: the network first imagines its first
    `from_step` steps in closed loop from the IS (mental simulation: what it would have done so
    far), then acts on from that internal state — how the robot takes over an action whose
    first primitive someone else did."""

    def __init__(self, brain: Brain, is_value: torch.Tensor, obs, feedback=FEEDBACK,
                 decode: str = DECODE, from_step: int = 0):
        self.brain, self.decode = brain, decode
        dt = brain.dtype
        m = brain.model
        self.state = m.init_state(torch.as_tensor(is_value, dtype=dt).reshape(1, -1),
                                  torch.ones(1, dtype=dt))
        self.r = torch.cat([torch.full((n,), float(f), dtype=dt)
                            for n, f in zip(brain.sizes, feedback, strict=True)])
        if from_step > 0:
            self.y = brain.x0.to(dt)[None]
            with torch.no_grad():
                for _ in range(from_step):
                    self.state, self.y = m.step(self.state, self.y)
        else:
            self.y = brain.encode(obs.P[None], obs.Vd[None], obs.Vv[None])

    @torch.no_grad()
    def predict(self, obs) -> np.ndarray:
        brain = self.brain
        x = self.r * brain.encode(obs.P[None], obs.Vd[None], obs.Vv[None]) + (1 - self.r) * self.y
        self.state, self.y = brain.model.step(self.state, x)
        return posture(brain, self.y, self.decode)[0]


def target(p_hat: np.ndarray, P: np.ndarray, lead: float = LEAD) -> np.ndarray:
    """The scaled arm target for a predicted posture: P_hat + lead (P_hat - measured P)."""
    return p_hat + lead * (p_hat - P)


def follow(env: Hoap3Env, P: np.ndarray, offset_cm: float = 0.0, seed: int | None = None,
           lead: float = LEAD) -> Execution:
    """Act out a given course of scaled postures P (T, 8) with `execute`'s arm-target rule
    (P(t+1) + lead (P(t+1) - measured P(t))): replaying a taught sequence this way bounds what
    acting from the network's predictions can reach."""
    obs = env.reset(offset_cm=offset_cm, mode="self", seed=seed)
    course = iter(P[1:])
    return _act(env, obs, lambda _: next(course), len(P), lead)


def _act(env: Hoap3Env, obs, predict, steps: int, lead: float) -> Execution:
    """Steps 1 .. steps-1 from observation `obs`: `predict(obs)` gives the next posture P_hat,
    the arm target is P_hat + lead (P_hat - measured P); the whole course is recorded and judged."""
    P, P_hat, block, Vv, Vd = [obs.P], [obs.P], [obs.block], [obs.Vv], [obs.Vd]
    P_clean, Vd_clean = map(list, zip(env.readings(), strict=True))
    for _ in range(steps - 1):
        p_hat = predict(obs)
        obs = env.step_scaled(target(p_hat, obs.P, lead))
        P.append(obs.P)
        P_hat.append(p_hat)
        block.append(obs.block)
        Vv.append(obs.Vv)
        Vd.append(obs.Vd)
        for rec, reading in zip((P_clean, Vd_clean), env.readings(), strict=True):
            rec.append(reading)
    block = np.asarray(block)
    return Execution(judge(block), np.asarray(P), np.asarray(P_hat), block, np.asarray(Vv),
                     np.asarray(Vd), np.asarray(P_clean), np.asarray(Vd_clean))


def trial_seed(seed: int, k: int, offset_cm: float = 0.0) -> int:
    """The noise seed of trial k at an offset, from a table's seed (replays leave the offset
    out: one seed per trial across the taught offsets)."""
    return seed * 100_003 + 1000 * k + int(10 * offset_cm) + 500


def replay_table(brain: Brain, demos, trials: int = 3, noise: float = NOISE, seed: int = 0,
                 lead: float = LEAD, decode: str = DECODE) -> dict[str, dict]:
    """Replay every taught self sequence's measured posture as arm targets (`follow`), raw and
    after the P map's round trip (Eq 1, then `decode`), `trials` times with seeded noise: how much
    of the execution gap the map's code alone accounts for. {sequence: {"raw": [labels],
    "tpm": [labels], "action": a}}."""
    env = Hoap3Env(EnvConfig(obs_noise=noise, act_noise=noise, seed=seed))
    out = {}
    for d in demos:
        code = brain.maps["P"].encode(torch.as_tensor(d.P, dtype=torch.float64))
        courses = {"raw": d.P, "tpm": decode_posture(brain.maps["P"], code, decode).numpy()}
        out[d.file] = {"action": d.action}
        for name, P in courses.items():
            out[d.file][name] = [follow(env, P, d.offset_cm, trial_seed(seed, k),
                                        lead).outcome.label for k in range(trials)]
    return out


def success_table(brain: Brain, actions: list[str], offsets=TABLE_OFFSETS, trials: int = 3,
                  noise: float = NOISE, seed: int = 0,
                  feedback: tuple[float, float, float] = FEEDBACK,
                  lead: float = LEAD, workers: int | None = None, decode: str = DECODE,
                  intentions: dict[str, tuple[torch.Tensor, int]] | None = None,
                  ) -> dict[str, dict]:
    """Execute each learned action at each offset, `trials` times with seeded sensor and
    actuator noise; returns {action: {"ok": n, "runs": n, "labels": [...]}}. `intentions`
    ({action: (IS potentials, steps)}) acts an action out from another IS than the learned one,
    e.g. a cell of the IS map, or one the brain has not learned (a run succeeds when its
    outcome is that action).

    Every run resets the world with its own seed, so the runs are independent and are shared
    out over `workers` forked processes (default: one per available core; 1 runs them here),
    and `execute` runs on one torch thread: the table is the same whatever the number of
    workers or cores."""
    jobs = [(a, off, k) for a in actions for off in offsets for k in range(trials)]
    intentions = {a: intentions[a] if a in (intentions or {}) else (brain.is_of(a),
                                                                     brain.lengths[a])
                  for a in actions}
    labels = run_trials(brain, jobs, intentions, noise, seed, feedback, lead, workers, decode)
    table = {}
    for a in actions:
        got = [lab for (b, _, _), lab in zip(jobs, labels, strict=True) if b == a]
        table[a] = {"ok": sum(lab == a for lab in got), "runs": len(got), "labels": got}
    return table


def run_trials(brain: Brain, jobs: list[tuple[str, float, int]],
               intentions: dict[str, tuple[torch.Tensor, int]], noise: float = NOISE,
               seed: int = 0, feedback: tuple[float, float, float] = FEEDBACK,
               lead: float = LEAD, workers: int | None = None, decode: str = DECODE,
               record: bool = False) -> list:
    """Each job (action, offset_cm, trial k) acted out from `intentions[action]` (IS
    potentials, steps) with the noise seed `trial_seed(seed, k, offset_cm)`, shared out over
    `workers` forked processes (default: one per available core); returns each run's outcome
    label, or with `record` (label, its `Execution`), in the jobs' order."""
    extra = {"brain": brain, "intentions": intentions, "feedback": feedback, "decode": decode,
             "record": record}
    return _pooled(_worker_run, jobs, workers, noise, seed, lead, extra)


def follow_trials(jobs: list[tuple[np.ndarray, float, int]], noise: float = NOISE,
                  seed: int = 0, lead: float = LEAD,
                  workers: int | None = None) -> list[Execution]:
    """Each job (a course of scaled postures P (T, 8), offset_cm, trial k) acted out by
    `follow` with the noise seed `trial_seed(seed, k, offset_cm)`, shared out over `workers`
    forked processes as `run_trials`' are; the runs in the jobs' order."""
    return _pooled(_worker_follow, jobs, workers, noise, seed, lead, {})


def _pooled(fn, jobs, workers, noise: float, seed: int, lead: float, extra: dict) -> list:
    try:
        return fork_map(fn, jobs, workers, _worker_init, (noise, seed, lead, extra))
    finally:
        _WORKER.clear()          # where the runs were made here


_WORKER: dict = {}


def _worker_init(noise: float, seed: int, lead: float, extra: dict) -> None:
    if mp.parent_process() is not None:
        torch.set_num_threads(1)         # one core per worker, no thread pool across the fork
    _WORKER.update(extra, seed=seed, lead=lead,
                   env=Hoap3Env(EnvConfig(obs_noise=noise, act_noise=noise, seed=seed)))


def _worker_run(job) -> str | tuple[str, Execution]:
    a, off, k = job
    w = _WORKER
    is_value, steps = w["intentions"][a]
    ex = execute(w["brain"], is_value, w["env"], off, steps=steps,
                 seed=trial_seed(w["seed"], k, off),
                 feedback=w["feedback"], lead=w["lead"], decode=w["decode"])
    return (ex.outcome.label, ex) if w["record"] else ex.outcome.label


def _worker_follow(job) -> Execution:
    P, off, k = job
    w = _WORKER
    return follow(w["env"], P, off, trial_seed(w["seed"], k, off), w["lead"])


def format_table(table: dict[str, dict]) -> str:
    rows = [f"{'action':6s} {'success':>9s}  outcomes"]
    for a, r in table.items():
        rows.append(f"{a:6s} {r['ok']:>3d} / {r['runs']:<3d}  {' '.join(r['labels'])}")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> None:
    """python -m mtrnn.execute [--checkpoint outputs/latest] : print the success table."""

    ap = Parser(prog="python -m mtrnn.execute", description=main.__doc__)
    ap.add_argument("--checkpoint", default="outputs/latest",
                    help="a run directory or its checkpoint (default outputs/latest)")
    ap.add_argument("--actions", nargs="+", help="default: every learned action")
    ap.add_argument("--offsets", nargs="+", type=between(*OFFSET_CM),
                    help="object offsets (cm; default -2 -1 0 1 2, the evaluation's; with "
                         "--figure -2 0)")
    ap.add_argument("--trials", type=count(1), default=3)
    ap.add_argument("--noise", type=nonnegative, default=NOISE)
    ap.add_argument("--seed", type=count(0), default=0)
    ap.add_argument("--lead", type=finite, default=LEAD,
                    help="servo-lag lead on the arm target (0: P_hat as is, the paper's rule)")
    ap.add_argument("--decode", choices=DECODES, default=DECODE,
                    help="how the predicted P code becomes the arm target (default %(default)s;"
                         " mean: the paper's Eq 2)")
    ap.add_argument("--figure", metavar="PNG",
                    help="instead of the table: draw the block's course for each action at "
                         "each offset (noise-free), taught vs executed with --feedback and with "
                         "the all-real input")
    ap.add_argument("--replay", action="store_true",
                    help="instead of the table: replay each taught self sequence's posture as "
                         "arm targets, raw and through the P map (the bound on acting)")
    ap.add_argument("--feedback", type=shares(3), default=FEEDBACK,
                    help="share of the real P,Vd,Vv in the input (default "
                         f"{','.join(f'{v:g}' for v in FEEDBACK)}; 1,1,1: only the real "
                         "sensors, the paper's; 0,0,0: imagery played on the arms)")
    ap.add_argument("--region", nargs="+", metavar="ACTION", choices=ACTIONS,
                    help="instead of the learned IS: act each ACTION out from the deepest cell "
                         "of its region in the 21x21 IS map (mtrnn.ismap.deepest_cell), learned "
                         "or not (e.g. RL before the imitation)")
    ap.add_argument("--is", dest="is_act", nargs=2, type=between(0, 1), metavar=("A1", "A2"),
                    help="instead of the learned IS: act out this IS (initial activations), "
                         "judged as the action of --as")
    ap.add_argument("--as", dest="as_action", choices=ACTIONS, help="the action --is must do")
    a = ap.parse_args(argv)
    if (a.is_act is None) != (a.as_action is None):
        ap.error("--is and --as go together")
    if a.region and a.is_act:
        ap.error("--region and --is exclude each other")
    guarded(ap.prog, lambda: _main(a, ap))


def _main(a, ap) -> None:

    brain = Brain.from_run(a.checkpoint)
    unknown = [x for x in a.actions or [] if x not in brain.actions]
    if unknown:
        ap.error(f"--actions: {', '.join(unknown)} not learned by {a.checkpoint} (learned: "
                 f"{', '.join(brain.actions)})")
    fb = a.feedback
    if a.figure:
        if Path(a.figure).suffix.lower() != ".png" or not Path(a.figure).parent.is_dir():
            ap.error(f"--figure: {a.figure!r} must be a .png in an existing folder")
        courses_figure(brain, a.actions or brain.actions, fb, a.lead, a.offsets or FIGURE_OFFSETS,
                       a.decode).savefig(a.figure, dpi=100)
        print(f"wrote {a.figure}")
        return
    if a.replay:
        rows = replay_table(brain, load_demos(DEMOS, modes=("self",)), a.trials, a.noise,
                            a.seed, a.lead, a.decode)
        print(f"{'sequence':28s} {'raw':>7s} {'P map':>7s}")
        tot = {"raw": 0, "tpm": 0}
        for f, r in rows.items():
            ok = {k: sum(lab == r["action"] for lab in r[k]) for k in tot}
            tot = {k: tot[k] + ok[k] for k in tot}
            print(f"{f:28s} {ok['raw']:>3d} / {a.trials} {ok['tpm']:>3d} / {a.trials}"
                  f"  {' '.join(r['tpm'])}")
        n = a.trials * len(rows)
        print(f"{'all':28s} {tot['raw']:>3d} / {n} {tot['tpm']:>3d} / {n}")
        return
    intentions = given_intentions(brain, a, ap)
    table = success_table(brain, list(intentions) if intentions else a.actions or brain.actions,
                          tuple(a.offsets or TABLE_OFFSETS), a.trials, a.noise, a.seed, fb,
                          a.lead, decode=a.decode, intentions=intentions)
    print(format_table(table))


def given_intentions(brain: Brain, a, ap) -> dict[str, tuple[torch.Tensor, int]] | None:
    """The `--region` / `--is` intentions as `success_table` takes them, each as long as the
    learned action, or as its demonstrations where it was not learned; None: the learned IS."""
    if not (a.region or a.is_act):
        return None
    if a.region:
        m = is_map(brain)
        acts = {x: deepest_cell(m, x) for x in dict.fromkeys(a.region)}
        empty = [x for x, v in acts.items() if v is None]
        if empty:
            ap.error(f"--region: no cell of the IS map of {a.checkpoint} generates "
                     f"{', '.join(empty)} (shares: " + ", ".join(
                         f"{k} {100 * v:.0f}%" for k, v in m["share"].items()) + ")")
        for x, v in acts.items():
            print(f"{x}: the deepest cell of its region ({100 * m['share'][x]:.0f}% of the "
                  f"map) at IS activations ({v[0]:.3f}, {v[1]:.3f})")
    else:
        acts = {a.as_action: np.asarray(a.is_act, float)}
    demos = None
    out = {}
    for x, v in acts.items():
        if x in brain.lengths:
            steps = brain.lengths[x]
        else:
            demos = demos or load_demos(DEMOS)
            steps = action_steps(demos, x)
        out[x] = (torch.as_tensor(logit(v), dtype=brain.dtype), steps)
    return out


def courses_figure(brain: Brain, actions: list[str], feedback: tuple[float, float, float],
                   lead: float = LEAD, offsets=FIGURE_OFFSETS, decode: str = DECODE):
    """`mtrnn.figures.execution_courses` for each action and offset, noise-free: the taught
    sequence (where one was recorded) and executions with `feedback` and with the real input."""
    from mtrnn.figures import execution_courses

    taught = {(d.action, d.offset_cm): d.block for d in load_demos(DEMOS, modes=("self",))}
    env = Hoap3Env()
    panels = []
    for act in actions:
        for off in offsets:
            runs = {}
            for label, fb in ((f"feedback {','.join(f'{v:g}' for v in feedback)}", feedback),
                              ("all-real input", (1.0, 1.0, 1.0))):
                ex = execute(brain, brain.is_of(act), env, off, steps=brain.lengths[act],
                             feedback=fb, lead=lead, decode=decode)
                runs[f"{label}: {ex.outcome.label}"] = ex.block
            panels.append({"title": f"{act} at {off:+g} cm", "runs": runs,
                           "taught": taught.get((act, off))})
    return execution_courses(panels)


if __name__ == "__main__":
    main()
