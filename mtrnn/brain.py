"""The trained system as one object: three TPMs, the MTRNN, its action list and the classifier.

`Brain` is what `train.py` writes and what execution, maps, planning and recognition read. It
turns sensor vectors into IO codes and predictions back into sensor vectors (Eq 1-2), and knows
the IS of each learned action and how long its teaching sequences were.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
import torch

from mtrnn.checkpoint import CheckpointError
from mtrnn.checkpoint import load as load_ckpt
from mtrnn.checkpoint import save as save_ckpt
from mtrnn.classify import PrimitiveClassifier
from mtrnn.data import MODALITIES, decode, encode
from mtrnn.model import MTRNN, MTRNNConfig
from tpm.som import SOM, SOMConfig


@dataclass
class TPMConfig:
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
    def load(cls, path, expect: MTRNNConfig | None = None) -> tuple[Brain, dict, dict]:
        """Load a checkpoint; with `expect`, refuse one whose model size differs."""
        tensors, meta = load_ckpt(path)
        try:
            cfg = MTRNNConfig(**meta["mtrnn"])
            cfg.io_groups = tuple(cfg.io_groups)
            if expect is not None:
                diffs = [f"{k}: checkpoint {getattr(cfg, k)} vs config {getattr(expect, k)}"
                         for k in ("io_groups", "n_fast", "n_slow", "n_is", "n_mode")
                         if tuple(np.atleast_1d(getattr(cfg, k))) !=
                         tuple(np.atleast_1d(getattr(expect, k)))]
                if diffs:
                    raise CheckpointError(f"{path}: checkpoint is of another model size ("
                                          + "; ".join(diffs) + ")")
            dtype = getattr(torch, meta.get("dtype", "float32"))
            model = MTRNN(cfg, len(meta["actions"])).to(dtype)
            state = {k[len("model."):]: v for k, v in tensors.items() if k.startswith("model.")}
            missing = set(dict(model.named_parameters())) - set(state)
            if missing:
                raise CheckpointError(f"{path}: tensors missing: {sorted(missing)}")
            with torch.no_grad():
                for k, p in model.named_parameters():
                    if p.shape != state[k].shape:
                        raise CheckpointError(f"{path}: tensor model.{k} has shape "
                                              f"{tuple(state[k].shape)}, the config gives "
                                              f"{tuple(p.shape)}")
                    p.copy_(state[k])
            maps = {}
            for k in MODALITIES:
                m = SOM(SOMConfig(**meta["tpm"][k]), DIMS[k])
                m.ref.copy_(tensors[f"tpm.{k}.ref"])
                maps[k] = m
            clf = PrimitiveClassifier.from_state(meta["classifier"])
        except (KeyError, TypeError) as e:
            raise CheckpointError(f"{path}: checkpoint lacks or mangles {e}") from e
        return cls(maps, model, meta["actions"], clf, meta["lengths"], tensors["x0"]), \
            tensors, meta
