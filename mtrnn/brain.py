"""The trained system as one object: three TPMs, the MTRNN, its action list and the classifier.

`Brain` is what `train.py` writes and what execution, maps, planning and recognition read. It
turns sensor vectors into IO codes and predictions back into sensor vectors (Eq 1-2), and knows
the IS of each learned action and how long its teaching sequences were.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch

from mtrnn.checkpoint import CheckpointError, json_path
from mtrnn.checkpoint import load as load_ckpt
from mtrnn.checkpoint import save as save_ckpt
from mtrnn.classify import PrimitiveClassifier
from mtrnn.data import MODALITIES, decode, encode
from mtrnn.model import MTRNN, MTRNNConfig
from runio.checks import build, is_int, show
from tpm.som import SOM, SOMConfig


@dataclass
class TPMConfig:
    """The lattices of Arie et al. 2011 Sec 2.2.2 with our sigma of Eq 1 per modality. The
    paper's 0.1 makes the 8-D P code nearly flat and the 192-D retina code one-hot, so each is
    set for ~5-20 active units. The retina's is soft (2.0, not 0.5): a code that changes
    smoothly with the image makes acting on the real retina far more robust (executed 21/45
    against 9/45 at 0.5, 15/45 at 5.0). The neck angles' is 0.004, not 0.002: the untaught
    offsets -1 and +1 cm fall between the taught ones in a smoother code (over model seeds 0-7
    the trained actions executed 327/360 against 301/360); at 0.008 the IS map has 18 % X."""
    P: SOMConfig = field(default_factory=lambda: SOMConfig(rows=10, cols=10, sigma=0.003))
    Vd: SOMConfig = field(default_factory=lambda: SOMConfig(rows=6, cols=6, sigma=0.004))
    Vv: SOMConfig = field(default_factory=lambda: SOMConfig(rows=12, cols=12, sigma=2.0))


DIMS = {"P": 8, "Vd": 2, "Vv": 192}


class Brain:
    def __init__(self, maps: dict[str, SOM], model: MTRNN, actions: list[str],
                 classifier: PrimitiveClassifier, lengths: dict[str, int],
                 x0: torch.Tensor):
        self.maps, self.model, self.actions = maps, model, list(actions)
        self.classifier, self.lengths, self.x0 = classifier, dict(lengths), x0

    @property
    def sizes(self) -> tuple[int, ...]:
        return tuple(self.maps[k].size for k in MODALITIES)

    @property
    def dtype(self) -> torch.dtype:
        return self.model.W_cc.dtype

    def encode(self, P, Vd, Vv) -> torch.Tensor:
        return encode(self.maps, P, Vd, Vv).to(self.dtype)

    def decode(self, y: torch.Tensor) -> dict[str, np.ndarray]:
        return {k: v.detach().cpu().numpy() for k, v in decode(self.maps, y.double(),
                                                                self.sizes).items()}

    def is_of(self, action: str) -> torch.Tensor:
        if action not in self.actions:
            raise KeyError(f"action {action!r} was not learned; learned: {self.actions}")
        return self.model.IS.detach()[self.actions.index(action)]

    @torch.no_grad()
    def imagine(self, is_values: torch.Tensor, mode: float = 1.0, steps: int | None = None,
                ) -> dict[str, np.ndarray]:
        """Closed-loop imagery from IS rows (B, n_is): decoded P, Vd, Vv (B, T, dim) and the
        slow IS neurons' activations (B, T, n_is)."""
        is_values = torch.as_tensor(is_values, dtype=self.dtype).reshape(-1, self.model.cfg.n_is)
        B = is_values.shape[0]
        steps = steps or max(self.lengths.values())
        x0 = self.x0.to(self.dtype).expand(B, -1)
        out = self.model.closed_loop(is_values, torch.full((B,), float(mode), dtype=self.dtype),
                                     x0, steps)
        dec = self.decode(out["y_o"])
        dec["is_neurons"] = out["y_c"][:, :, self.model.is_idx].cpu().numpy()
        dec["y_o"] = out["y_o"].cpu().numpy()
        return dec

    # -- persistence -------------------------------------------------------------------------
    def tensors(self) -> dict[str, torch.Tensor]:
        t = {f"model.{k}": v for k, v in self.model.named_parameters()}
        t.update({f"tpm.{k}.ref": m.ref for k, m in self.maps.items()})
        t["x0"] = self.x0
        return t

    def meta(self) -> dict:
        return {"mtrnn": asdict(self.model.cfg),
                "tpm": {k: asdict(m.cfg) for k, m in self.maps.items()},
                "actions": self.actions, "lengths": self.lengths,
                "classifier": self.classifier.state(), "dtype": str(self.dtype).split(".")[-1]}

    def save(self, path, extra_tensors: dict | None = None, extra_meta: dict | None = None):
        save_ckpt(path, {**self.tensors(), **(extra_tensors or {})},
                  {**self.meta(), **(extra_meta or {})})

    @classmethod
    def from_run(cls, path, expect: MTRNNConfig | None = None) -> Brain:
        """The trained brain of a run directory (holding checkpoint.json, e.g. outputs/latest)
        or of a checkpoint path without suffix; see `load` for what is checked."""
        p = Path(path)
        if (p / "checkpoint.json").exists():
            p = p / "checkpoint"
        return cls.load(p, expect=expect)[0]

    @classmethod
    def load(cls, path, expect: MTRNNConfig | None = None) -> tuple[Brain, dict, dict]:
        """Load a checkpoint; with `expect`, refuse one whose model size differs. Everything
        the JSON and the tensors say is checked first (types, sizes, shapes, finite values):
        one CheckpointError lists every problem, naming the file."""
        tensors, meta = load_ckpt(path)
        where = json_path(path)
        problems: list[str] = []

        def need(key, ok, what):
            v = meta.get(key)
            if key not in meta:
                problems.append(f"missing key {key!r}")
            elif not ok(v):
                problems.append(f"{key!r} must be {what}, got {show(v)}")
            else:
                return v
            return None

        cfg = build(MTRNNConfig, meta["mtrnn"], "mtrnn", problems, complete=True) if isinstance(
            meta.get("mtrnn"), dict) else need("mtrnn", lambda v: False, "an object")
        if cfg is not None and not problems:
            problems += [f"mtrnn: {p}" for p in cfg.validate()]
        actions = need("actions", lambda v: isinstance(v, list) and v and all(
            isinstance(a, str) and a for a in v) and len(set(v)) == len(v),
            "a list of distinct action names")
        lengths = need("lengths", lambda v: isinstance(v, dict) and all(
            is_int(n) and 2 <= n <= 1000 for n in v.values()),
            "an object of step counts in 2..1000")
        if actions and lengths is not None and set(actions) - set(lengths):
            problems.append(f"'lengths' lacks {sorted(set(actions) - set(lengths))}")
        dtype = meta.get("dtype", "float32")
        if dtype not in ("float32", "float64"):
            problems.append(f"'dtype' must be float32 or float64, got {show(dtype)}")
        som = {}
        tpm = need("tpm", lambda v: isinstance(v, dict), "an object")
        if tpm is not None:
            for k in MODALITIES:
                if k not in tpm:
                    problems.append(f"tpm: missing map {k!r}")
                else:
                    som[k] = build(SOMConfig, tpm[k], f"tpm.{k}", problems, complete=True)
                    problems += som[k].validate(f"tpm.{k}")
        if cfg is not None and len(som) == len(MODALITIES) and not problems:
            units = tuple(som[k].rows * som[k].cols for k in MODALITIES)
            if tuple(cfg.io_groups) != units:
                problems.append(f"mtrnn.io_groups {list(cfg.io_groups)} are not the TPMs' "
                                f"units {list(units)}")
        clf = need("classifier", lambda v: isinstance(v, dict), "an object")
        if clf is not None:
            problems += PrimitiveClassifier.state_problems(clf)
            if actions and isinstance(clf.get("templates"), dict):
                lack = sorted({p for a in actions for p in a} - set(clf["templates"]))
                if lack:
                    problems.append(f"classifier.templates lacks {lack}, primitives of the "
                                    f"learned actions {actions}")
        if not problems and expect is not None:
            diffs = [f"{k}: checkpoint {getattr(cfg, k)} vs config {getattr(expect, k)}"
                     for k in ("io_groups", "n_fast", "n_slow", "n_is", "n_mode")
                     if tuple(np.atleast_1d(getattr(cfg, k))) !=
                     tuple(np.atleast_1d(getattr(expect, k)))]
            if diffs:
                raise CheckpointError(f"{where}: checkpoint is of another model size ("
                                      + "; ".join(diffs) + ")")
        if problems:
            raise CheckpointError(f"{where}: " + "; ".join(problems))
        model = MTRNN(cfg, len(actions)).to(getattr(torch, dtype))
        maps = {k: SOM(c, DIMS[k]) for k, c in som.items()}
        want = {f"model.{k}": p.shape for k, p in model.named_parameters()}
        want.update({f"tpm.{k}.ref": m.ref.shape for k, m in maps.items()})
        want["x0"] = torch.Size([model.n_io])
        for k, shape in want.items():
            if k not in tensors:
                problems.append(f"tensor {k} missing")
            elif not tensors[k].is_floating_point():
                problems.append(f"tensor {k} has dtype {str(tensors[k].dtype)[6:]}, expected "
                                "a float")
            elif tensors[k].shape != shape:
                problems.append(f"tensor {k} has shape {tuple(tensors[k].shape)}, the "
                                f"config (mtrnn, tpm, actions) gives {tuple(shape)}")
        if problems:
            raise CheckpointError(f"{where}: " + "; ".join(problems))
        with torch.no_grad():
            for k, p in model.named_parameters():
                p.copy_(tensors[f"model.{k}"])
            for k, m in maps.items():
                m.ref.copy_(tensors[f"tpm.{k}.ref"])
        brain = cls(maps, model, actions, PrimitiveClassifier.from_state(clf),
                    {a: lengths[a] for a in actions}, tensors["x0"])
        return brain, tensors, meta
