"""Checkpoints: tensors in safetensors, everything else in JSON, written atomically as a pair.

`<path>.json` holds the config, the action list, the classifier templates, the epoch, the loss
history and the optimizer's scalars, and names its tensors file, `<path>.<sha256[:16]>.
safetensors` (the MTRNN's parameters `model.*`, the TPM reference vectors `tpm.*`, the
optimizer's moment tensors `optim.*`), with that file's whole sha256, so a truncated or
mismatched pair is caught on loading. A save writes the new tensors file beside the old one,
then replaces the JSON (the commit point), then removes the tensors file the old JSON named: a
crash at any moment leaves one whole checkpoint, the new or the previous. Non-finite tensors are
refused on saving and on loading. Nothing is pickled.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import torch
from safetensors.torch import load as load_bytes
from safetensors.torch import save as save_bytes

from runio.atomic import remove_dead_temps, write_bytes, write_json

FORMAT = "mtrnn-checkpoint/1"


class CheckpointError(ValueError):
    pass


def nonfinite_tensors(tensors: dict[str, torch.Tensor]) -> list[str]:
    return sorted(k for k, v in tensors.items()
                  if v.is_floating_point() and not bool(torch.isfinite(v).all()))


def _tensor_files(path: Path) -> list[Path]:
    """The tensors files a checkpoint at `path` may have written (this format's names)."""
    pat = re.compile(re.escape(path.name) + r"(\.[0-9a-f]{16})?\.safetensors")
    return [p for p in path.parent.glob(f"{path.name}*.safetensors") if pat.fullmatch(p.name)]


def save(path: Path | str, tensors: dict[str, torch.Tensor], meta: dict) -> None:
    path = Path(path)
    if path.suffix in (".json", ".safetensors"):
        path = path.with_suffix("")
    bad = nonfinite_tensors(tensors)
    if bad:
        raise CheckpointError(f"{path}: not saved, tensors with NaN/inf: {', '.join(bad)} "
                              "(the previous checkpoint is kept)")
    path.parent.mkdir(parents=True, exist_ok=True)
    data = save_bytes({k: v.detach().contiguous().cpu() for k, v in tensors.items()})
    digest = hashlib.sha256(data).hexdigest()
    st = path.with_name(f"{path.name}.{digest[:16]}.safetensors")
    write_bytes(st, data)
    write_json(json_path(path),
               {"format": FORMAT, "safetensors": st.name, "sha256": digest, **meta})
    for p in _tensor_files(path):
        if p != st:
            p.unlink(missing_ok=True)
    remove_dead_temps(path.parent, f"{path.name}.*.safetensors.tmp-*")


def _meta_problems(js: Path, meta) -> list[str]:
    if not isinstance(meta, dict):
        return [f"{js}: not an {FORMAT} checkpoint (not a JSON object)"]
    if meta.get("format") != FORMAT:
        return [f"{js}: 'format' is {meta.get('format')!r}, not {FORMAT!r} (not a checkpoint "
                "of this toolkit, or of another version)"]
    p = []
    name = meta.get("safetensors")
    if not isinstance(name, str) or not name.endswith(".safetensors") or Path(name).name != name:
        p.append(f"{js}: 'safetensors' must name a .safetensors file beside it, got "
                 f"{name!r}")
    digest = meta.get("sha256")
    if not (isinstance(digest, str) and re.fullmatch(r"[0-9a-f]{64}", digest)):
        p.append(f"{js}: 'sha256' must be 64 hex digits, got {digest!r}")
    return p


def json_path(path: Path | str) -> Path:
    """The JSON half of a checkpoint given as `<path>`, `<path>.json` or its run directory."""
    path = Path(path)
    if path.is_dir():
        return path / "checkpoint.json"
    if path.suffix in (".json", ".safetensors"):
        return path.with_suffix(".json")
    return path.with_name(path.name + ".json")


def load(path: Path | str) -> tuple[dict[str, torch.Tensor], dict]:
    """Read a checkpoint pair; one CheckpointError naming the file for anything wrong."""
    js = json_path(path)
    if not js.is_file():
        raise CheckpointError(f"{path}: no checkpoint there (no {js}; `python train.py` "
                              "writes one)")
    try:
        meta = json.loads(js.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise CheckpointError(f"{js}: not valid JSON ({e}); the checkpoint is corrupt") from e
    problems = _meta_problems(js, meta)
    if problems:
        raise CheckpointError("; ".join(problems))
    st = js.with_name(meta["safetensors"])
    if not st.is_file():
        raise CheckpointError(f"{st}: missing (the checkpoint's tensors)")
    data = st.read_bytes()
    if hashlib.sha256(data).hexdigest() != meta["sha256"]:
        raise CheckpointError(f"{st}: contents do not match the sha256 in {js.name} "
                              "(truncated or corrupt)")
    try:
        tensors = load_bytes(data)
    except Exception as e:  # safetensors raises its own error types
        raise CheckpointError(f"{st}: cannot be read ({e})") from e
    bad = nonfinite_tensors(tensors)
    if bad:
        raise CheckpointError(f"{st}: tensors with NaN/inf: {', '.join(bad)} (a diverged "
                              "model; use an earlier checkpoint or train again)")
    return tensors, meta
