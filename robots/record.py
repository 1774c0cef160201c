"""Record the teaching sequences into `data/demos/` (docs/design.md).

    python -m robots.record                # the 24 shipped sequences into data/demos/
    python -m robots.record --out /tmp/d   # elsewhere
    python -m robots.record corpus=large   # 152 sequences into data/demos_large/ (not shipped)
    python -m robots.record corpus=wide    # 32 sequences into data/demos_wide/ (not shipped)
    python -m robots.record corpus=setdown # 3 sequences into data/demos_setdown/ (shipped)

The set is Arie et al. (2011) Sec 3.1's: the robot's own RK, RL, UK, UL at object offsets -2, 0,
+2 cm, and the demonstrator's at views 0, +15, -15 deg (RL is recorded in self mode too, as the
reference for judging imitation; training leaves it out). The `large` corpus, for training at
scale (`loop.distributed`, docs/sweeps.md), is the same four actions at 17 offsets (-2..+2 cm in
0.25 cm steps) and 21 views (-25..+25 deg in 2.5 deg steps): 152 sequences. The `wide` corpus
adds the offsets -3 and +3 cm to the shipped set (32 sequences), for acting beyond the taught
+-2 cm (docs/results.md, *Every seed*). The `setdown` corpus (shipped) is the robot's own UL at
-2, 0, +2 cm with U setting the block down 2 cm to the right of where it lifted it, so that L
grasps the block elsewhere than where the action began; the imitation adds it to its teaching
(`data.extra`; docs/mtrnn.md, *Imitation*).

Recording is deterministic: on one machine the files are the same byte for byte; across CPUs
MuJoCo's floats may differ in the last bits (measured: ~1e-9 in P, ~1e-6 in the block pose),
which `tests/test_demos.py` allows for with a stated tolerance. It is all-or-nothing, and
`--out` never replaces a folder that holds anything but a previous recording (see
`robots.demos.write_demos`).
"""

from __future__ import annotations

import hashlib
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from robots.demos import SCHEMA_VERSION, RecordError, npz_bytes, replaceable_problems, write_demos
from robots.model import mjcf_sha256
from robots.outcome import ACTIONS, judge
from robots.teacher import Teacher, TeacherConfig
from runio.cli import Parser, guarded

DATA = Path(__file__).resolve().parent.parent / "data"


@dataclass(frozen=True)
class Corpus:
    """A set of teaching sequences: the robot's own actions at `offsets` (cm) and the
    demonstrator's at `views` (deg), each action of `actions` with each U set-down displacement
    of `set_downs` (cm to the right; `TeacherConfig.u_set_down_m`, only the U actions differ)."""
    offsets: tuple[float, ...]
    views: tuple[float, ...]
    folder: Path
    actions: tuple[str, ...] = ACTIONS
    set_downs: tuple[float, ...] = (0.0,)


CORPORA = {
    "shipped": Corpus((-2.0, 0.0, 2.0), (0.0, 15.0, -15.0), DATA / "demos"),
    "large": Corpus(tuple(-2.0 + 0.25 * i for i in range(17)),
                    tuple(-25.0 + 2.5 * i for i in range(21)), DATA / "demos_large"),
    "wide": Corpus((-3.0, -2.0, 0.0, 2.0, 3.0), (0.0, 15.0, -15.0), DATA / "demos_wide"),
    # the robot's own UL with U setting the block down 2 cm to the right of where it lifted it,
    # for the imitation (docs/results.md, *L taught after a displaced U, in the imitation*)
    "setdown": Corpus((-2.0, 0.0, 2.0), (), DATA / "demos_setdown", actions=("UL",),
                      set_downs=(2.0,)),
}
DEFAULT_OUT = CORPORA["shipped"].folder


def sequence_plan(corpus: str = "shipped") -> list[tuple[str, str, float, float, float]]:
    """(action, mode, offset_cm, view_deg, set_down_cm) of every sequence of `corpus`, in file
    order."""
    c = CORPORA[corpus]
    plan = [(a, "self", o, 0.0, sd) for a in c.actions for sd in c.set_downs for o in c.offsets]
    plan += [(a, "other", 0.0, v, 0.0) for a in c.actions for v in c.views]
    return plan


def file_name(action: str, mode: str, offset_cm: float, view_deg: float,
              set_down_cm: float = 0.0) -> str:
    if mode == "self":
        moved = f"_setdown{set_down_cm:+g}cm" if set_down_cm else ""
        return f"self_{action}_offset{offset_cm:+g}cm{moved}.npz"
    return f"other_{action}_view{view_deg:+g}deg.npz"


def record(out: Path | str | None = None,
           on_sequence: Callable[[int, dict], None] | None = None, verbose: bool = True,
           corpus: str = "shipped") -> dict:
    """Record every sequence of `sequence_plan(corpus)` and write them to `out` (default: the
    corpus's folder); returns the index.

    `on_sequence(i, entry)` is called after each sequence is recorded (before anything is
    written); an exception raised there aborts the recording and leaves `out` untouched.
    """
    if corpus not in CORPORA:
        raise RecordError(f"corpus must be one of {', '.join(CORPORA)}, got {corpus!r}")
    out = CORPORA[corpus].folder if out is None else out
    problems = replaceable_problems(out)
    if problems:             # before the recording's seconds are spent
        raise RecordError(problems[0])
    teacher = Teacher()
    teachers = {0.0: teacher}       # one per U set-down, sharing the world
    files, entries = {}, []
    t0 = time.perf_counter()
    plan = sequence_plan(corpus)
    for i, (action, mode, off, view, sd) in enumerate(plan):
        if sd not in teachers:
            teachers[sd] = Teacher(teacher.env, TeacherConfig(u_set_down_m=sd / 100))
        ep = teachers[sd].run(action, mode=mode, offset_cm=off, view_deg=view)
        arrays = ep.arrays()
        outcome = judge(arrays["block"])
        name = file_name(action, mode, off, view, sd)
        files[name] = npz_bytes(arrays)
        entry = {
            "file": name, "action": action, "mode": mode, "offset_cm": off, "view_deg": view,
            **({"set_down_cm": sd} if sd else {}),
            "steps": int(len(arrays["P"])), "outcome_ok": outcome.ok(action),
            "outcome": outcome.label, "sha256": hashlib.sha256(files[name]).hexdigest(),
        }
        entries.append(entry)
        if verbose:
            print(f"[{i + 1:2d}/{len(plan)}] {name:32s} {entry['steps']:3d} steps  outcome "
                  f"{outcome.label} {'ok' if entry['outcome_ok'] else 'FAILED'}", flush=True)
        if on_sequence is not None:
            on_sequence(i, entry)
    env = teacher.env
    index = {
        "schema_version": SCHEMA_VERSION,
        "mjcf_sha256": mjcf_sha256(),
        "control_hz": env.cfg.control_hz,
        "nq": int(env.model.nq),
        "arrays": {"P": "arm joints scaled to [0,1] by range (r pitch, roll, yaw, elbow; l ...)",
                   "Vd": "neck pan, tilt scaled to [0,1]",
                   "Vv": "16x12 retina row-major; 0 other, .375 green, .625 blue, .875 red",
                   "block": "block position (m) and quaternion w,x,y,z",
                   "qpos": "full MuJoCo qpos", "target": "arm position targets, scaled",
                   "labels": "per-step primitive: H home, R, U, K, L (evaluation only)"},
        "sequences": entries,
    }
    write_demos(out, index, files)
    if verbose:
        ok = sum(e["outcome_ok"] for e in entries)
        print(f"wrote {len(entries)} sequences to {out} in {time.perf_counter() - t0:.1f} s; "
              f"{ok}/{len(entries)} outcomes ok")
    return index


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m robots.record", description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None,
                    help="output folder (default: data/demos, data/demos_<corpus> for the others)")
    ap.add_argument("--corpus", choices=tuple(CORPORA), default="shipped",
                    help="shipped: the 24 sequences of the paper's set; large: 152; wide: 32, "
                         "with offsets -3 and +3 cm; setdown: 3, the robot's UL with U setting "
                         "the block down 2 cm to the right, for the imitation (also written "
                         "corpus=large)")
    ap.add_argument("--quiet", action="store_true")
    # `corpus=large`, as the Hydra commands write their keys
    argv = [f"--corpus={a.split('=', 1)[1]}" if a.startswith("corpus=") else a
            for a in (sys.argv[1:] if argv is None else argv)]
    args = ap.parse_args(argv)
    index = guarded(ap.prog, lambda: record(args.out, verbose=not args.quiet,
                                            corpus=args.corpus))
    return 0 if all(e["outcome_ok"] for e in index["sequences"]) else 1


if __name__ == "__main__":
    sys.exit(main())
