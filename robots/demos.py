"""Teaching sequences on disk (docs/design.md): one `.npz` per sequence plus `index.json`.

Arrays per sequence (T steps): `P` (T, 8), `Vd` (T, 2), `Vv` (T, 192), `block` (T, 7), `qpos`
(T, nq) for replay, `target` (T, 8) the scaled arm targets, `labels` (T,) the per-step primitive
(H for the still home phases; for evaluation only). `index.json` holds `schema_version`, the
MJCF's hash, the control rate and one entry per sequence. Files are loaded with
`allow_pickle=False`; `load_demos` checks everything and raises one `DemoError` listing every
problem, each naming its file.

Writing is all-or-nothing: `write_demos` fills a temporary sibling folder, then swaps it in
(`runio.atomic.replace_folder`: one atomic exchange on Linux and macOS), so an interrupted
recording leaves the previous `data/demos/` as it was, and a reader never finds it missing. It
refuses to replace a folder that is not a recording (one holding files its index.json does not
name), so `--out` can't delete a user's files.

Validation: every index entry's keys are typed (`file` a relative path inside the folder,
`offset_cm` / `view_deg` finite numbers, `steps` an integer, `outcome_ok` true or false, the
optional `set_down_cm` a number), no sequence appears twice, and each file's arrays are checked
for shape, length, dtype, range, labels and NaN.
"""

from __future__ import annotations

import hashlib
import io
import json
import shutil
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robots.env import MODES, OFFSET_CM, VIEW_DEG
from robots.model import CLASS_VALUES
from robots.outcome import ACTIONS
from runio.atomic import new_folder, recover_folder, replace_folder
from runio.checks import is_int, is_real, show

SCHEMA_VERSION = 1
LABELS = ("H", "R", "U", "K", "L")
MAX_STEPS = 200
#: name -> trailing shape (None: taken from the index's `nq`)
ARRAY_SHAPES = {"P": (8,), "Vd": (2,), "Vv": (192,), "block": (7,), "qpos": None,
                "target": (8,), "labels": ()}
ENTRY_KEYS = ("file", "action", "mode", "offset_cm", "view_deg", "steps", "outcome_ok")


class DemoError(ValueError):
    """A demonstration folder or file is malformed; the message lists every problem found."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__(problems[0] if len(problems) == 1 else
                         f"{len(problems)} problems in the demonstrations:\n  "
                         + "\n  ".join(problems))


#: The fields of `sequence_key`, as the refusal of a repeated sequence names them.
KEY_FIELDS = "'action', 'mode', 'offset_cm', 'view_deg' and 'set_down_cm'"


def sequence_key(action: str, mode: str, offset_cm, view_deg, set_down_cm=0.0) -> tuple:
    """A sequence's identity: its action, mode, offset, view and set-down (`KEY_FIELDS`)."""
    return action, mode, float(offset_cm), float(view_deg), float(set_down_cm)


def describe_key(key: tuple) -> str:
    action, mode, offset, view, set_down = key
    return (f"{action} {mode} offset {offset:g} cm view {view:g} deg set-down "
            f"{set_down:g} cm")


@dataclass
class Demo:
    file: str
    action: str
    mode: str
    offset_cm: float
    view_deg: float
    outcome_ok: bool
    arrays: dict[str, np.ndarray] = field(repr=False)
    # how far (cm, to the right) the teacher's U set the block down from where it lifted it
    # (`robots.teacher.TeacherConfig.u_set_down_m`; 0 in the paper's set)
    set_down_cm: float = 0.0
    # the first step whose prediction the training loss counts (step 0 is the given input,
    # never a prediction); a practised run is taught from its first primitive's peak on
    # (`mtrnn.practice`, `PracticeConfig.whole_runs`). Not stored in the .npz
    loss_from: int = 1

    @property
    def steps(self) -> int:
        return len(self.arrays["P"])

    @property
    def key(self) -> tuple:
        """What makes a sequence itself (`sequence_key`): no two loaded at once may share it."""
        return sequence_key(self.action, self.mode, self.offset_cm, self.view_deg,
                            self.set_down_cm)

    def __getattr__(self, name: str) -> np.ndarray:
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)


# -- writing -------------------------------------------------------------------------------------
def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """An .npz archive with fixed timestamps, so the same arrays give the same bytes."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(arrays):
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            arr = io.BytesIO()
            np.lib.format.write_array(arr, np.ascontiguousarray(arrays[name]),
                                      allow_pickle=False)
            zf.writestr(info, arr.getvalue())
    return buf.getvalue()


class RecordError(ValueError):
    """The recorder's output folder can't be used (it holds files that are not a recording)."""


def replaceable_problems(out: Path | str) -> list[str]:
    """Why `out` may not be replaced by a recording: it is a file, or a non-empty folder that
    holds anything but an index.json and the files it names (a previous recording)."""
    out = Path(out)
    if not out.exists() and not out.is_symlink():
        return []
    if not out.is_dir():
        return [f"{out} exists and is not a folder"]
    names = {p.name for p in out.iterdir()}
    if not names:
        return []
    try:
        index = json.loads((out / "index.json").read_text())
        ours = {"index.json"} | {e["file"] for e in index["sequences"]}
    except (OSError, ValueError, KeyError, TypeError):
        ours = set()          # no readable index: nothing in it is a recording's
    extra = sorted(names - ours)
    if extra:
        shown = ", ".join(extra[:5]) + (f" and {len(extra) - 5} more" if len(extra) > 5 else "")
        return [f"{out} holds files that are not part of a recording ({shown}); it is not "
                "replaced (choose another folder, or move them)"]
    return []


def write_demos(out: Path | str, index: dict, files: dict[str, bytes]) -> None:
    """Write `files` and `index.json` into `out` all at once (see the module docstring)."""
    out = Path(out)
    recover_folder(out)
    problems = replaceable_problems(out)
    if problems:
        raise RecordError(problems[0])
    tmp = new_folder(out)
    try:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        (tmp / "index.json").write_text(json.dumps(index, indent=1) + "\n")
        replace_folder(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# -- reading -------------------------------------------------------------------------------------
def _read_index(root: Path) -> tuple[dict | None, list[str]]:
    path = root / "index.json"
    if not path.is_file():
        hint = ("record with `python -m robots.record`" if not root.is_dir()
                or not any(root.iterdir()) else "not a demonstration folder?")
        return None, [f"{path}: missing ({hint})"]
    try:
        index = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        return None, [f"{path}: not valid JSON ({e})"]
    except OSError as e:
        return None, [f"{path}: cannot be read ({e.strerror})"]
    problems = []
    if not isinstance(index, dict):
        return None, [f"{path}: top level must be an object"]
    v = index.get("schema_version")
    if not (is_int(v) and v == SCHEMA_VERSION):
        problems.append(f"{path}: schema_version is {show(v)}, this code reads {SCHEMA_VERSION}")
    if not isinstance(index.get("sequences"), list):
        problems.append(f"{path}: 'sequences' must be a list")
    elif not index["sequences"]:
        problems.append(f"{path}: 'sequences' is empty (no demonstrations)")
    nq = index.get("nq")
    if "nq" in index and not (is_int(nq) and 0 < nq <= 1000):
        problems.append(f"{path}: 'nq' must be an integer in 1..1000, got {show(nq)}")
    if "mjcf_sha256" in index and not _is_sha(index["mjcf_sha256"]):
        problems.append(f"{path}: 'mjcf_sha256' must be 64 hex digits, got "
                        f"{show(index['mjcf_sha256'])}")
    arrays = index.get("arrays", {})
    if not isinstance(arrays, dict):
        problems.append(f"{path}: 'arrays' must map array names to descriptions")
    else:
        problems += [f"{path}: arrays.{k} must be a description (a string), got {show(v)}"
                     for k, v in arrays.items() if not isinstance(v, str)]
    hz = index.get("control_hz")
    if "control_hz" in index and not (is_real(hz) and 0 < hz <= 1000):
        problems.append(f"{path}: 'control_hz' must be a number in (0, 1000], got {show(hz)}")
    return index, problems


def check_arrays(where: str, arrays: dict[str, np.ndarray], nq: int | None = None) -> list[str]:
    """Every problem with one sequence's arrays (shapes, lengths, ranges, labels, NaN)."""
    problems = []
    problems += [f"{where}: missing array '{n}'" for n in ARRAY_SHAPES if n not in arrays]
    T = len(arrays["P"]) if "P" in arrays and arrays["P"].ndim >= 1 else None
    if T is not None and not 2 <= T <= MAX_STEPS:
        return problems + [f"{where}: {T} steps, expected 2..{MAX_STEPS}"]
    for name, arr in arrays.items():
        if name not in ARRAY_SHAPES:
            continue
        shape = ARRAY_SHAPES[name]
        if shape is None:
            shape = (nq,) if nq is not None else arr.shape[1:]
        if arr.ndim != 1 + len(shape) or tuple(arr.shape[1:]) != tuple(shape):
            problems.append(f"{where}: '{name}' has shape {arr.shape}, expected (T, "
                            f"{', '.join(map(str, shape))})".replace(", )", ")"))
            continue
        if T is not None and len(arr) != T:
            problems.append(f"{where}: '{name}' has {len(arr)} steps, 'P' has {T}")
            continue
        if name == "labels":
            if arr.dtype.kind != "U":
                problems.append(f"{where}: 'labels' has dtype {arr.dtype}, expected strings "
                                f"{LABELS}")
                continue
            bad = sorted(set(arr.tolist()) - set(LABELS))
            if bad:
                problems.append(f"{where}: unknown primitive labels {bad} (known: {LABELS})")
            continue
        if not np.issubdtype(arr.dtype, np.floating):
            problems.append(f"{where}: '{name}' has dtype {arr.dtype}, expected float")
            continue
        if not np.isfinite(arr).all():
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
            problems.append(f"{where}: '{name}' has NaN/inf (first at index {bad})")
            continue
        if name in ("P", "Vd", "target") and (arr.min() < 0 or arr.max() > 1):
            problems.append(f"{where}: '{name}' outside [0, 1] (min {arr.min():.3g}, "
                            f"max {arr.max():.3g})")
        if name == "Vv" and not np.isin(arr, CLASS_VALUES).all():
            problems.append(f"{where}: 'Vv' holds values other than {CLASS_VALUES.tolist()}")
    return problems


def load_npz(path: Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def _is_sha(v) -> bool:
    return isinstance(v, str) and len(v) == 64 and all(c in "0123456789abcdef" for c in v)


#: the largest U set-down displacement an index entry may name (cm)
SET_DOWN_CM = 5.0
#: index entry key -> (check, what it must be); `outcome`, `sha256` and `set_down_cm` (0 when
#: absent) are optional
ENTRY_TYPES = {
    "file": (lambda v: isinstance(v, str) and v.endswith(".npz"), "a file name ending in .npz"),
    "action": (lambda v: v in ACTIONS, f"one of {', '.join(ACTIONS)}"),
    "mode": (lambda v: v in MODES, f"one of {', '.join(MODES)}"),
    "offset_cm": (lambda v: is_real(v) and OFFSET_CM[0] <= v <= OFFSET_CM[1],
                  f"a number in [{OFFSET_CM[0]:g}, {OFFSET_CM[1]:g}]"),
    "view_deg": (lambda v: is_real(v) and VIEW_DEG[0] <= v <= VIEW_DEG[1],
                 f"a number in [{VIEW_DEG[0]:g}, {VIEW_DEG[1]:g}]"),
    "steps": (lambda v: is_int(v) and 2 <= v <= MAX_STEPS, f"an integer in 2..{MAX_STEPS}"),
    "outcome_ok": (lambda v: isinstance(v, bool), "true or false"),
    "outcome": (lambda v: isinstance(v, str), "a string"),
    "set_down_cm": (lambda v: is_real(v) and abs(v) <= SET_DOWN_CM,
                    f"a number in [-{SET_DOWN_CM:g}, {SET_DOWN_CM:g}]"),
    "sha256": (lambda v: _is_sha(v), "64 hex digits"),
}


def _check_entry(root: Path, where: str, e: dict) -> list[str]:
    problems = [f"{where}: missing key '{k}'" for k in ENTRY_KEYS if k not in e]
    for k, v in e.items():
        if k in ENTRY_TYPES and not ENTRY_TYPES[k][0](v):
            problems.append(f"{where}: '{k}' must be {ENTRY_TYPES[k][1]}, got {show(v)}")
    f = e.get("file")
    if isinstance(f, str) and f.endswith(".npz"):
        p = Path(f)       # by name, not resolved: a file may be a link to elsewhere
        if p.is_absolute() or ".." in p.parts:
            problems.append(f"{where}: 'file' {f!r} points outside the data folder {root}")
    return problems


def load_demos(root: Path | str = "data/demos", actions: tuple[str, ...] | None = None,
               modes: tuple[str, ...] | None = None, allow_none: bool = False) -> list[Demo]:
    """Load and validate every sequence in `root` (optionally only some actions / modes; a
    selection that leaves none is an error too, unless `allow_none`: a folder that only adds
    to another's)."""
    root = Path(root)
    index, problems = _read_index(root)
    if index is None or problems:
        raise DemoError(problems)
    nq = index.get("nq")
    demos, seen_files, seen_keys = [], {}, {}
    for i, e in enumerate(index["sequences"]):
        if not isinstance(e, dict):
            problems.append(f"{root / 'index.json'}: sequences[{i}] is not an object")
            continue
        f = e.get("file")
        where = str(root / f) if isinstance(f, str) else f"{root / 'index.json'} sequences[{i}]"
        entry_problems = _check_entry(root, where, e)
        problems += entry_problems
        if entry_problems:
            continue
        set_down = float(e.get("set_down_cm", 0.0))
        key = sequence_key(e["action"], e["mode"], e["offset_cm"], e["view_deg"], set_down)
        for seen, k, what in ((seen_files, e["file"], "'file'"), (seen_keys, key, KEY_FIELDS)):
            if k in seen:          # one problem per repeated entry
                problems.append(f"{where}: sequences[{i}] repeats the {what} of sequences"
                                f"[{seen[k]}] ({describe_key(key)})")
                break
        seen_files.setdefault(e["file"], i)
        seen_keys.setdefault(key, i)
        if actions is not None and e["action"] not in actions:
            continue
        if modes is not None and e["mode"] not in modes:
            continue
        path = root / e["file"]
        if not path.is_file():
            problems.append(f"{where}: file missing")
            continue
        if "sha256" in e and hashlib.sha256(path.read_bytes()).hexdigest() != e["sha256"]:
            problems.append(f"{where}: contents do not match the sha256 in index.json "
                            "(corrupt or edited; re-record)")
            continue
        try:
            arrays = load_npz(path)
        except Exception as ex:  # a damaged zip raises several kinds of error
            problems.append(f"{where}: cannot be read as .npz ({type(ex).__name__}: {ex})")
            continue
        p = check_arrays(where, arrays, nq)
        if not p and len(arrays["P"]) != e["steps"]:
            p.append(f"{where}: {len(arrays['P'])} steps, index.json says {e['steps']}")
        problems += p
        if not p:
            demos.append(Demo(file=e["file"], action=e["action"], mode=e["mode"],
                              offset_cm=float(e["offset_cm"]), view_deg=float(e["view_deg"]),
                              outcome_ok=e["outcome_ok"], arrays=arrays,
                              set_down_cm=set_down))
    if not problems and not demos and not allow_none:
        problems.append(f"{root}: no sequences of actions {list(actions or ACTIONS)} in modes "
                        f"{list(modes or MODES)}")
    if problems:
        raise DemoError(problems)
    return demos


def load_folders(roots: list[Path | str], actions: tuple[str, ...] | None = None,
                 modes: tuple[str, ...] | None = None) -> list[Demo]:
    """`load_demos` of each folder in turn, the first with at least one sequence selected, the
    others possibly none (they add to it). A sequence that an earlier folder already holds (the
    same `KEY_FIELDS`) is refused as within one folder: loaded twice it would silently weigh
    double in training. Every folder's problems come in one `DemoError`."""
    demos, problems, seen = [], [], {}
    for i, root in enumerate(map(Path, roots)):
        try:
            got = load_demos(root, actions, modes, allow_none=i > 0)
        except DemoError as ex:
            problems += ex.problems
            continue
        for d in got:
            if d.key in seen:
                problems.append(f"{root / d.file}: repeats {seen[d.key]} of an earlier folder "
                                f"({describe_key(d.key)}); leave one of the two folders out")
            else:
                seen[d.key] = root / d.file
        demos += got
    if problems:
        raise DemoError(problems)
    return demos
