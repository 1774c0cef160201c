"""Checks shared by every loader and config: types by a dataclass's annotations, finite numbers.

Hydra's structured configs already check types, but not that a float is finite (`optim.lr=nan`
passes OmegaConf), and plain YAML or JSON (a DNF architecture, a demonstration index, a
checkpoint's metadata) is checked by nobody else. Both functions return problems as strings,
each naming its key, so a caller collects every problem into one message.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from numbers import Real
from typing import Any


def show(v: Any) -> str:
    """A value for a message: numpy scalars as plain Python (`5`, not `np.int64(5)`)."""
    if hasattr(v, "item") and callable(v.item) and getattr(v, "ndim", None) == 0:
        v = v.item()
    return repr(v)


def nonfinite(obj: Any, where: str = "") -> list[str]:
    """Every NaN or infinite float inside a config (dataclasses, dicts, lists), by dotted key."""
    out = []
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            out += nonfinite(getattr(obj, f.name), f"{where}.{f.name}" if where else f.name)
    elif isinstance(obj, dict):
        for k, v in obj.items():
            out += nonfinite(v, f"{where}.{k}" if where else str(k))
    elif isinstance(obj, list | tuple):
        for i, v in enumerate(obj):
            out += nonfinite(v, f"{where}[{i}]")
    elif isinstance(obj, float) and not math.isfinite(obj):
        out.append(f"{where} must be a finite number, got {obj}")
    return out


def is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def is_real(v: Any) -> bool:
    """A finite real number (an int or a float, not a bool)."""
    return isinstance(v, Real) and not isinstance(v, bool) and math.isfinite(v)


def _type_name(tp) -> str:
    return getattr(tp, "__name__", None) or str(tp).replace("typing.", "")


def check_value(tp, v: Any, where: str) -> list[str]:
    """Problems of value `v` against annotation `tp` (int, float, str, bool, list[X],
    tuple[X, ...], dict[K, V], X | None, Any; dataclasses are built by `build`)."""
    if tp is Any:
        return []
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if v is None and type(None) in args:
            return []
        rest = [a for a in args if a is not type(None)]
        for a in rest:
            if not check_value(a, v, where):
                return []
        return check_value(rest[0], v, where) if len(rest) == 1 else \
            [f"{where} must be {' or '.join(map(_type_name, args))}, got {show(v)}"]
    if tp is bool:
        return [] if isinstance(v, bool) else [f"{where} must be true or false, got {show(v)}"]
    if tp is int:
        return [] if is_int(v) else [f"{where} must be an integer, got {show(v)}"]
    if tp is float:
        return [] if is_real(v) else [f"{where} must be a finite number, got {show(v)}"]
    if tp is str:
        return [] if isinstance(v, str) else [f"{where} must be a string, got {show(v)}"]
    if origin in (list, tuple):
        if not isinstance(v, list | tuple):
            return [f"{where} must be a list, got {show(v)}"]
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(v) != len(args):
                return [f"{where} must have {len(args)} items, got {len(v)}"]
            return [p for i, (a, x) in enumerate(zip(args, v, strict=True))
                    for p in check_value(a, x, f"{where}[{i}]")]
        item = args[0] if args else Any
        return [p for i, x in enumerate(v) for p in check_value(item, x, f"{where}[{i}]")]
    if origin is dict:
        if not isinstance(v, dict):
            return [f"{where} must be a mapping, got {show(v)}"]
        kt, vt = args if args else (Any, Any)
        return [p for k, x in v.items()
                for p in check_value(kt, k, f"{where} key {k!r}") + check_value(vt, x,
                                                                               f"{where}.{k}")]
    if isinstance(tp, type) and not isinstance(v, tp):
        return [f"{where} must be {_type_name(tp)}, got {show(v)}"]
    return []


def read_yaml(path, error: type[Exception] = ValueError) -> Any:
    """A YAML file's data, or `error` with one line naming the file and why it cannot be read."""
    from pathlib import Path

    import yaml

    path = Path(path)
    try:
        return yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise error(f"{path}: cannot read ({e})".splitlines()[0]) from e


def build(cls, data: Any, where: str, problems: list[str], complete: bool = False):
    """A `cls` dataclass from plain data (YAML, JSON), every field type-checked by its
    annotation and nested dataclasses built alike; unknown keys are problems, and with
    `complete` so are missing ones (a file we wrote, e.g. a checkpoint's config, has them
    all: a default in their place would silently change what was saved). Problems are
    appended to `problems`; on any, the fields in question keep their defaults."""
    if not isinstance(data, dict):
        problems.append(f"{where}: expected a mapping, got {show(data)}")
        return cls()
    hints = typing.get_type_hints(cls)
    order = [f.name for f in dataclasses.fields(cls) if f.init]
    known = set(order)
    bad = sorted(set(map(str, data)) - known)
    if bad:
        problems.append(f"{where}: unknown keys {bad}; known {sorted(known)}")
    if complete:
        problems += [f"{where}: missing key {n!r}" for n in order if n not in data]
    kw = {}
    for name in [n for n in order if n in data]:
        tp, v, key = hints[name], data[name], f"{where}.{name}"
        origin = typing.get_origin(tp)
        item = (typing.get_args(tp) or (None,))[0]
        inner = [a for a in (typing.get_args(tp) or (tp,)) if a is not type(None)]
        dc = next((a for a in inner if dataclasses.is_dataclass(a)), None)
        if origin is not list and dc is not None and not (
                v is None and type(None) in typing.get_args(tp)):
            kw[name] = build(dc, v, key, problems, complete)
            continue
        if origin is list and dataclasses.is_dataclass(item):
            if not isinstance(v, list):
                problems.append(f"{key} must be a list, got {show(v)}")
            else:
                kw[name] = [build(item, x, f"{key}[{i}]", problems, complete)
                            for i, x in enumerate(v)]
            continue
        p = check_value(tp, v, key)
        if p:
            problems += p
            continue
        kw[name] = (float(v) if tp is float else list(v) if origin is list
                    else tuple(v) if origin is tuple else v)
    try:
        return cls(**kw)
    except (TypeError, ValueError) as e:
        problems.append(f"{where}: {e}")
        return cls()


def omegaconf_message(e: BaseException) -> str:
    """One line for an OmegaConf / Hydra error: the key it is about and what is wrong (their
    own messages span several lines of internals)."""
    skip = ("full_key", "object_type", "reference_type", "Config search path", "provider=")
    parts, err = [], e
    while err is not None:
        lines = [ln.strip() for ln in str(err).splitlines()]
        parts.append(" ".join(ln for ln in lines if ln and not ln.startswith(skip)))
        err = err.__cause__
    msg = ": ".join(dict.fromkeys(p for p in parts if p))
    key = getattr(e, "full_key", None)
    return f"{key}: {msg}" if key and key not in msg else msg
