"""Recognising a demonstrator's action (Arie et al. 2011 Sec 2.2.5 and 3.2.2).

`recognize` (the default, and what `train.py` reports) names each observed sequence by the
online intention evidence of `mtrnn.evidence`, run over the recorded steps exactly as the robot
runs it while watching: the learned intention with the lowest cumulative prediction error, or
"novel" when no learned intention explains the observation. So offline and online recognition
agree by construction.

`infer` is the paper's error regression, kept for comparison: with the weights frozen, the IS
that best explains the sequence is found by back-propagating the open-loop KL loss of Eq 6 to
the IS only, from several starts per sequence, and the action it names is the primitive
classifier's label of the robot's own imagery from that IS (measured on the default first model:
5 of 9 sequences as trained on one machine, 8 of 9 as trained on another, against 9 of 9, and
the unlearned RL called novel, by the evidence).

    python -m mtrnn.recognize [--checkpoint outputs/latest] [--method evidence|inference]
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass

import numpy as np
import torch

from mtrnn import backends, evidence
from mtrnn.backends.torch_backend import kl_loss
from mtrnn.brain import Brain
from mtrnn.data import make_batch
from mtrnn.evidence import EvidenceConfig
from mtrnn.optimizers import Adam
from mtrnn.planner import logit, random_starts
from robots.demos import Demo
from runio.cli import Parser, guarded


@dataclass
class RecognizeConfig:
    starts: int = 4
    iterations: int = 40
    lr: float = 0.3
    seed: int = 0
    backend: str = "auto"     # of the IS gradients (mtrnn.backends; CPU)


def recognize(brain: Brain, demos: list[Demo], cfg: EvidenceConfig | None = None) -> dict:
    """Each demonstrator sequence named by the intention evidence (`mtrnn.evidence`); the
    accuracy counts a sequence of an unlearned action as right when it is called novel."""
    t0 = time.perf_counter()
    hist = [evidence.run(brain, d.P, d.Vd, d.Vv, cfg) for d in demos]
    labels = [h.label for h in hist]
    truth = [d.action if d.action in brain.actions else "novel" for d in demos]
    return {"labels": labels, "truth": truth, "method": "evidence",
            "nll": [h.nll[-1].tolist() for h in hist],
            "switch_gain": [float(h.switch_gain.max()) for h in hist],
            "unexplained": [float(h.unexplained.max()) for h in hist],
            "accuracy": float(np.mean([a == b for a, b in zip(labels, truth, strict=True)])),
            "wall_s": time.perf_counter() - t0}


def infer(brain: Brain, demos: list[Demo], cfg: RecognizeConfig | None = None) -> dict:
    """The paper's recognition by IS inference (see the module docstring)."""
    cfg = cfg or RecognizeConfig()
    t0 = time.perf_counter()
    S, dt = cfg.starts, brain.dtype
    batch = make_batch(demos, brain.maps, sorted({d.action for d in demos}))
    model = copy.deepcopy(brain.model)
    for p in model.parameters():
        p.requires_grad_(False)
    n = len(demos)
    z0 = logit(random_starts(n * S, cfg.seed, model.cfg.n_is))
    model.IS = torch.nn.Parameter(torch.tensor(z0, dtype=dt))
    rows = torch.arange(n * S)
    q = batch.q.to(dt).repeat_interleave(S, 0)
    mask = batch.mask.to(dt).repeat_interleave(S, 0)
    mode = batch.mode.to(dt).repeat_interleave(S, 0)
    opt = Adam([model.IS], lr=cfg.lr)
    with backends.get(cfg.backend).training_pass(model, q, mask, rows, mode) as bptt:
        for _ in range(cfg.iterations):
            _, _, grads = bptt(1.0)
            model.IS.grad = grads["IS"] * (n * S)      # bptt averages over the batch
            opt.step()
    with torch.no_grad():
        y = model.open_loop(model.IS, mode, q)["y_o"]
        kl = kl_loss(q, mask, y, dims=(1, 2))      # step 0 is the given input: no term
    kl = kl.reshape(n, S)
    best = kl.argmin(1)
    is_rows = model.IS.detach().reshape(n, S, -1)[torch.arange(n), best]
    img = brain.imagine(is_rows, mode=1.0)
    labels = [brain.classifier(P) for P in img["P"]]
    truth = [d.action for d in demos]
    return {"labels": labels, "truth": truth, "is": is_rows.tolist(), "method": "inference",
            "loss": kl[torch.arange(n), best].tolist(),
            "accuracy": float(np.mean([a == b for a, b in zip(labels, truth, strict=True)])),
            "wall_s": time.perf_counter() - t0}


def main(argv: list[str] | None = None) -> None:
    ap = Parser(prog="python -m mtrnn.recognize")
    ap.add_argument("--checkpoint", default="outputs/latest")
    ap.add_argument("--demos", default="data/demos")
    ap.add_argument("--method", choices=("evidence", "inference"), default="evidence",
                    help="the online intention evidence (default) or the paper's IS inference")
    a = ap.parse_args(argv)
    guarded(ap.prog, lambda: _main(a))


def _main(a) -> None:
    from robots.demos import load_demos

    brain = Brain.from_run(a.checkpoint)
    demos = load_demos(a.demos, modes=("other",))
    if a.method == "inference":
        demos = [d for d in demos if d.action in brain.actions]
        r = infer(brain, demos)
    else:
        r = recognize(brain, demos)
    for d, lab in zip(demos, r["labels"], strict=True):
        print(f"  {d.action} view {d.view_deg:+4.0f} deg -> {lab}")
    print(f"recognised {sum(a == b for a, b in zip(r['labels'], r['truth'], strict=True))} of "
          f"{len(demos)} demonstrator sequences ({100 * r['accuracy']:.0f}%) by "
          f"{r['method']} in {r['wall_s']:.1f} s; learned actions {brain.actions}")


if __name__ == "__main__":
    main()
