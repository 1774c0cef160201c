"""Teaching sequences on disk (DESIGN Sec 4): one `.npz` per sequence plus `index.json`.

Arrays per sequence (T steps): `P` (T, 8), `Vd` (T, 2), `Vv` (T, 192), `block` (T, 7), `qpos`
(T, nq) for replay, `target` (T, 8) the scaled arm targets, `labels` (T,) the per-step primitive
(H for the still home phases; for evaluation only). `index.json` holds `schema_version`, the
MJCF's hash, the control rate and one entry per sequence. Files are loaded with
`allow_pickle=False`; `load_demos` checks everything and raises one `DemoError` listing every
problem, each naming its file.

Writing is all-or-nothing: `write_demos` fills a temporary sibling folder, then swaps it in with
two renames, so an interrupted recording leaves the previous `data/demos/` as it was.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robots.model import CLASS_VALUES
from robots.outcome import ACTIONS

SCHEMA_VERSION = 1
MODES = ("self", "other")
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
        super().__init__(f"{len(problems)} problem(s) in the demonstrations:\n  "
                         + "\n  ".join(problems))


@dataclass
class Demo:
    file: str
    action: str
    mode: str
    offset_cm: float
    view_deg: float
    outcome_ok: bool
    arrays: dict[str, np.ndarray] = field(repr=False)

    @property
    def steps(self) -> int:
        return len(self.arrays["P"])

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


def write_demos(out: Path | str, index: dict, files: dict[str, bytes]) -> None:
    """Write `files` and `index.json` into `out` all at once (see the module docstring)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f"{out.name}.tmp-", dir=out.parent))
    try:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        (tmp / "index.json").write_text(json.dumps(index, indent=1) + "\n")
        for p in tmp.iterdir():
            with open(p, "rb") as f:
                os.fsync(f.fileno())
        old = out.with_name(f"{out.name}.old-{os.getpid()}")
        if out.exists():
            os.rename(out, old)
        os.rename(tmp, out)
        shutil.rmtree(old, ignore_errors=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# -- reading -------------------------------------------------------------------------------------
def _read_index(root: Path) -> tuple[dict | None, list[str]]:
    path = root / "index.json"
    if not path.is_file():
        return None, [f"{path}: missing (record with `python -m robots.record`)"]
    try:
        index = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        return None, [f"{path}: not valid JSON ({e})"]
    problems = []
    if not isinstance(index, dict):
        return None, [f"{path}: top level must be an object"]
    if index.get("schema_version") != SCHEMA_VERSION:
        problems.append(f"{path}: schema_version is {index.get('schema_version')!r}, "
                        f"this code reads {SCHEMA_VERSION}")
    if not isinstance(index.get("sequences"), list):
        problems.append(f"{path}: 'sequences' must be a list")
    return index, problems


def check_arrays(where: str, arrays: dict[str, np.ndarray], nq: int | None = None) -> list[str]:
    """Every problem with one sequence's arrays (shapes, lengths, ranges, labels, NaN)."""
    problems = []
    problems += [f"{where}: missing array '{n}'" for n in ARRAY_SHAPES if n not in arrays]
    T = len(arrays["P"]) if "P" in arrays and arrays["P"].ndim >= 1 else None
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
        if name == "labels":
            bad = sorted(set(arr.tolist()) - set(LABELS))
            if bad:
                problems.append(f"{where}: unknown primitive labels {bad} (known: {LABELS})")
            continue
        if not np.issubdtype(arr.dtype, np.floating):
            problems.append(f"{where}: '{name}' has dtype {arr.dtype}, expected float")
            continue
        if not np.isfinite(arr).all():
            bad = np.argwhere(~np.isfinite(arr))[0]
            problems.append(f"{where}: '{name}' has NaN/inf (first at index {tuple(bad)})")
            continue
        if name in ("P", "Vd", "target") and (arr.min() < 0 or arr.max() > 1):
            problems.append(f"{where}: '{name}' outside [0, 1] (min {arr.min():.3g}, "
                            f"max {arr.max():.3g})")
        if name == "Vv" and not np.isin(arr, CLASS_VALUES).all():
            problems.append(f"{where}: 'Vv' holds values other than {CLASS_VALUES.tolist()}")
    if T is not None and not 2 <= T <= MAX_STEPS:
        problems.append(f"{where}: {T} steps, expected 2..{MAX_STEPS}")
    return problems


def load_npz(path: Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def _check_entry(where: str, e: dict) -> list[str]:
    problems = [f"{where}: missing key '{k}'" for k in ENTRY_KEYS if k not in e]
    if "action" in e and e["action"] not in ACTIONS:
        problems.append(f"{where}: unknown action {e['action']!r} (known: {', '.join(ACTIONS)})")
    if "mode" in e and e["mode"] not in MODES:
        problems.append(f"{where}: unknown mode {e['mode']!r} (known: {', '.join(MODES)})")
    return problems


def load_demos(root: Path | str = "data/demos", actions: tuple[str, ...] | None = None,
               modes: tuple[str, ...] | None = None) -> list[Demo]:
    """Load and validate every sequence in `root` (optionally only some actions / modes)."""
    root = Path(root)
    index, problems = _read_index(root)
    if index is None or problems:
        raise DemoError(problems)
    nq = index.get("nq")
    demos = []
    for i, e in enumerate(index["sequences"]):
        if not isinstance(e, dict):
            problems.append(f"{root / 'index.json'}: sequences[{i}] is not an object")
            continue
        where = str(root / str(e.get("file", f"sequences[{i}]")))
        entry_problems = _check_entry(where, e)
        problems += entry_problems
        if entry_problems:
            continue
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
                              outcome_ok=bool(e["outcome_ok"]), arrays=arrays))
    if problems:
        raise DemoError(problems)
    return demos
