"""What every command does with bad input: one line `prog: error: ...` on stderr, exit status 2,
no traceback, and no run folder left behind that holds nothing but Hydra's bookkeeping.

Errors that reach a user are those of bad input (ValueError and its kin: DemoError,
CheckpointError, ArchitectureError), of the system (OSError: a full disk, a permission) and of
the run itself (RuntimeError: a diverged training, MemoryError); each message names the file, key
or argument it is about. Argument types for argparse live here too, so every command checks its
numbers alike.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from collections.abc import Callable
from pathlib import Path

from runio.process import flush_denormals

ERRORS = (ValueError, OSError, RuntimeError, KeyError, MemoryError)
#: what Hydra and TensorBoard put into a run folder before any result (besides the .log)
BOOKKEEPING = (".hydra", "tb")


def message(e: BaseException) -> str:
    if isinstance(e, KeyError) and e.args:
        return str(e.args[0])
    if isinstance(e, MemoryError):
        return f"out of memory ({e})" if str(e) else "out of memory"
    return str(e)


def fail(prog: str, msg: str) -> None:
    print(f"{prog}: error: {msg}", file=sys.stderr)
    sys.exit(2)


def discard_run_dir(run_dir: Path | str) -> None:
    """Remove a run folder that holds no result (only Hydra's `.hydra/`, TensorBoard's `tb/` and
    the run's log), then its date folder if that is left empty: a failed command leaves
    nothing. A folder with a result (a checkpoint, a summary) is kept."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        return
    if any(p.name not in BOOKKEEPING and not (p.suffix == ".log" and p.is_file())
           for p in run_dir.iterdir()):
        return
    shutil.rmtree(run_dir, ignore_errors=True)
    parent = run_dir.parent
    try:
        if parent.name[:4].isdigit() and not any(parent.iterdir()):
            parent.rmdir()
    except OSError:
        pass


def guarded(prog: str, fn: Callable[[], object], run_dir: Path | str | None = None,
            log_file: Path | str | None = None):
    """Run `fn`; a user-facing error becomes one line and exit 2. A result-less `run_dir` is
    removed; one with results keeps the error line in its `log_file`, with its time. The work
    runs with denormal floats flushed (`runio.process`), as every command of the toolkit."""
    flush_denormals()
    try:
        return fn()
    except ERRORS as e:
        msg = message(e)
        if run_dir is not None:
            discard_run_dir(run_dir)
        if log_file is not None and Path(log_file).parent.is_dir():
            append_log(log_file, f"error: {msg}")
        fail(prog, msg)


def append_log(path: Path | str, msg: str) -> None:
    """A line with its time appended to a run's log, in the format of the entry points' file
    handler (conf/hydra/job_logging/run_log.yaml)."""
    from datetime import datetime

    stamp = datetime.now().strftime("%Y-%m-%d %H:%M:%S,%f")[:-3]
    with open(path, "a") as f:
        f.write(f"{stamp} {msg}\n")


# -- argparse --------------------------------------------------------------------------------------
class Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (`prog: error: ... (see --help)`), exit 2."""

    def error(self, message: str):
        fail(self.prog, f"{message} (see --help)")

def finite(s: str) -> float:
    try:
        v = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {s!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {s!r}")
    return v


def nonnegative(s: str) -> float:
    v = finite(s)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {s!r}")
    return v


def count(least: int) -> Callable[[str], int]:
    """An integer >= `least`."""
    def parse(s: str) -> int:
        try:
            v = int(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {s!r}") from None
        if v < least:
            raise argparse.ArgumentTypeError(f"must be >= {least}, got {s!r}")
        return v
    parse.__name__ = f"integer >= {least}"
    return parse


def between(lo: float, hi: float) -> Callable[[str], float]:
    def parse(s: str) -> float:
        v = finite(s)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"must be in [{lo:g}, {hi:g}], got {s!r}")
        return v
    parse.__name__ = f"number in [{lo:g}, {hi:g}]"
    return parse


def shares(n: int) -> Callable[[str], tuple[float, ...]]:
    """`n` comma-separated shares in [0, 1] (e.g. --feedback 0.3,0.5,0.2)."""
    def parse(s: str) -> tuple[float, ...]:
        parts = s.split(",")
        try:
            v = tuple(float(p) for p in parts)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {n} comma-separated numbers in [0, 1], "
                                             f"got {s!r}") from None
        if len(v) != n or not all(0 <= x <= 1 for x in v):
            raise argparse.ArgumentTypeError(f"must be {n} comma-separated numbers in [0, 1], "
                                             f"got {s!r}")
        return v
    parse.__name__ = f"{n} shares"
    return parse


def existing_dir(s: str) -> Path:
    p = Path(s)
    if not p.is_dir():
        raise argparse.ArgumentTypeError(f"no such folder: {s!r}")
    return p
