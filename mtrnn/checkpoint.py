"""Checkpoints: tensors in safetensors, everything else in JSON, written atomically.

`<path>.safetensors` holds the MTRNN's parameters (`model.*`), the TPM reference vectors
(`tpm.*`) and the optimizer's moment tensors (`optim.*`); `<path>.json` holds the config, the
action list, the classifier templates, the epoch, the loss history and the optimizer's scalars,
and the safetensors file's sha256, so a truncated or mismatched pair is caught on loading. Both
files are written to temporaries and renamed into place (JSON last), so an interrupted save
leaves the previous checkpoint whole. Nothing is pickled.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import torch
from safetensors.torch import load_file, save_file

from runio.atomic import write_json

FORMAT = "mtrnn-checkpoint/1"


class CheckpointError(ValueError):
    pass


def save(path: Path | str, tensors: dict[str, torch.Tensor], meta: dict) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    st = path.with_suffix(".safetensors")
    tmp = st.with_name(st.name + ".tmp")
    save_file({k: v.detach().contiguous().cpu() for k, v in tensors.items()}, str(tmp))
    digest = hashlib.sha256(tmp.read_bytes()).hexdigest()
    os.replace(tmp, st)
    meta = {"format": FORMAT, "safetensors": st.name, "sha256": digest, **meta}
    write_json(path.with_suffix(".json"), meta)


def load(path: Path | str) -> tuple[dict[str, torch.Tensor], dict]:
    """Read a checkpoint pair; one CheckpointError naming the file for anything wrong."""
    path = Path(path)
    js = path.with_suffix(".json") if path.suffix != ".json" else path
    if js.is_dir():
        js = js / "checkpoint.json"
    if not js.is_file():
        raise CheckpointError(f"{js}: no checkpoint there")
    try:
        meta = json.loads(js.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise CheckpointError(f"{js}: not valid JSON ({e}); the checkpoint is corrupt") from e
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise CheckpointError(f"{js}: not an {FORMAT} checkpoint")
    st = js.with_name(meta["safetensors"])
    if not st.is_file():
        raise CheckpointError(f"{st}: missing (the checkpoint's tensors)")
    if hashlib.sha256(st.read_bytes()).hexdigest() != meta["sha256"]:
        raise CheckpointError(f"{st}: contents do not match the sha256 in {js.name} "
                              "(truncated or corrupt)")
    try:
        tensors = load_file(str(st))
    except Exception as e:  # safetensors raises its own error types
        raise CheckpointError(f"{st}: cannot be read ({e})") from e
    return tensors, meta
