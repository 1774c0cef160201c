"""Atomic file and folder writes: the data goes to a temporary beside the target, is flushed to
disk and renamed over it, so a reader or a rerun never meets half a file and an old file is
replaced only once the new one is whole (the brief: bad input or a crash overwrites nothing
half-way).

A folder (the demonstrations) is swapped in by one atomic exchange of the two directory
entries where the system has one (Linux `renameat2(RENAME_EXCHANGE)`, macOS `renamex_np(
RENAME_SWAP)`), so there is no moment without the folder. Elsewhere it takes two renames, and
`recover_folder` puts the previous folder back if a crash fell between them. Temporaries are
named `<target>.tmp-<pid>-...` and `<target>.old-<pid>-...`, so the leftovers of a killed
process (its pid gone) are recognised and removed by the next writer.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path


def write_bytes(path: Path | str, data: bytes) -> None:
    path = Path(path)
    remove_dead_temps(path.parent, f"{path.name}.tmp-*")
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    fsync_dir(path.parent)


def write_json(path: Path | str, data: dict) -> None:
    """`data` as indented JSON (a run's summary.json, timeline.json), atomically."""
    write_bytes(path, (json.dumps(data, indent=1) + "\n").encode())


def fsync_dir(path: Path | str) -> None:
    """Make a rename or a new entry in `path` durable (a no-op where directories can't be
    opened, e.g. Windows)."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _libc():
    name = ctypes.util.find_library("c")
    try:
        return ctypes.CDLL(name, use_errno=True) if name else None
    except OSError:
        return None


def exchange(a: Path, b: Path) -> bool:
    """Swap the directory entries `a` and `b` in one atomic step; False where the system or
    the file system has no such call (nothing is changed then)."""
    libc = _libc()
    if libc is None:
        return False
    try:
        if sys.platform.startswith("linux") and hasattr(libc, "renameat2"):
            at_fdcwd, rename_exchange = -100, 2
            r = libc.renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b),
                               rename_exchange)
        elif sys.platform == "darwin" and hasattr(libc, "renamex_np"):
            r = libc.renamex_np(os.fsencode(a), os.fsencode(b), 0x2)   # RENAME_SWAP
        else:
            return False
    except (AttributeError, OSError):
        return False
    return r == 0


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True
    return True


def _pid_of(name: str) -> int | None:
    m = re.search(r"\.(?:tmp|old)-(\d+)", name)
    return int(m.group(1)) if m else None


def remove_dead_temps(folder: Path | str, pattern: str) -> None:
    """Remove the temporaries matching `pattern` in `folder` whose writing process is gone
    (what a kill left behind); a live writer's are left alone."""
    for p in Path(folder).glob(pattern):
        pid = _pid_of(p.name)
        if pid is not None and not _pid_alive(pid):
            if p.is_dir():
                shutil.rmtree(p, ignore_errors=True)
            else:
                p.unlink(missing_ok=True)


def _leftovers(out: Path, kind: str) -> list[Path]:
    """`out`'s temporaries of `kind` (tmp, old) whose writing process is gone, newest first."""
    found = []
    for p in out.parent.glob(f"{out.name}.{kind}-*"):
        pid = _pid_of(p.name)
        if pid is None or not _pid_alive(pid):
            found.append(p)
    return sorted(found, key=lambda p: p.stat().st_mtime, reverse=True)


def recover_folder(out: Path | str) -> None:
    """Undo what a killed `replace_folder` left: put the previous folder back if the new one
    never arrived, and remove dead writers' temporaries."""
    out = Path(out)
    olds = _leftovers(out, "old")
    if not out.exists() and olds:
        os.rename(olds.pop(0), out)
    for p in olds + _leftovers(out, "tmp"):
        shutil.rmtree(p, ignore_errors=True)


def new_folder(out: Path | str) -> Path:
    """An empty temporary folder beside `out`, with the permissions a plain mkdir would give
    (mkdtemp's are 0700)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f"{out.name}.tmp-{os.getpid()}-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)
    return tmp


def replace_folder(tmp: Path | str, out: Path | str) -> None:
    """Make the complete folder `tmp` the folder `out`, atomically where the system allows
    (see the module docstring); the previous `out` is removed afterwards."""
    tmp, out = Path(tmp), Path(out)
    for p in tmp.iterdir():
        with open(p, "rb") as f:
            os.fsync(f.fileno())
    fsync_dir(tmp)
    if out.exists() and exchange(tmp, out):
        fsync_dir(out.parent)
        shutil.rmtree(tmp, ignore_errors=True)    # now the previous folder
        return
    old = Path(tempfile.mkdtemp(prefix=f"{out.name}.old-{os.getpid()}-", dir=out.parent))
    os.rmdir(old)
    if out.exists():
        os.rename(out, old)
    os.rename(tmp, out)
    fsync_dir(out.parent)
    shutil.rmtree(old, ignore_errors=True)
