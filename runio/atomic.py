"""Atomic file writes: the data goes to a temporary beside the target, is flushed to disk and
renamed over it, so a reader or a rerun never meets half a file and an old file is replaced only
once the new one is whole (the brief: bad input or a crash overwrites nothing half-way)."""

from __future__ import annotations

import json
import os
from pathlib import Path


def write_bytes(path: Path | str, data: bytes) -> None:
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_json(path: Path | str, data: dict) -> None:
    """`data` as indented JSON (a run's summary.json, timeline.json), atomically."""
    write_bytes(path, (json.dumps(data, indent=1) + "\n").encode())
