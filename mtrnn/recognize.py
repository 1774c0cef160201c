"""Recognising a demonstrator's action by IS inference (Arie et al. 2011 Sec 2.2.5 and 3.2.2).

With the weights frozen, the IS that best explains an observed sequence (demonstrator mode, no
proprioceptive target) is found by error regression: the open-loop KL loss of Eq 6 is
back-propagated to the IS only, from several starts per sequence at once, and the start with
the lowest loss wins. The action it names is the label of the robot's own (self-mode) imagery
from that IS, by the primitive classifier, so a recognised action is one the robot could do.

    python -m mtrnn.recognize [--checkpoint outputs/latest]     # accuracy on the 12 sequences
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass

import numpy as np
import torch

from mtrnn.brain import Brain
from mtrnn.data import make_batch
from mtrnn.optimizers import Adam
from mtrnn.planner import logit, random_starts
from mtrnn.shards import ShardedBPTT
from robots.demos import Demo
from runio.cli import Parser, guarded


@dataclass
class RecognizeConfig:
    starts: int = 4
    iterations: int = 40
    lr: float = 0.3
    seed: int = 0


def recognize(brain: Brain, demos: list[Demo], cfg: RecognizeConfig | None = None) -> dict:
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
    with ShardedBPTT(model, q, mask, rows, mode, shards=1) as bptt:   # laid out once
        for _ in range(cfg.iterations):
            _, _, grads = bptt(1.0)
            model.IS.grad = grads["IS"] * (n * S)      # bptt averages over the batch
            opt.step()
    with torch.no_grad():
        y = model.open_loop(model.IS, mode, q)["y_o"]
        kl = (mask * q * (torch.log(q + 1e-12) - torch.log(y + 1e-12))).sum((1, 2))
    kl = kl.reshape(n, S)
    best = kl.argmin(1)
    is_rows = model.IS.detach().reshape(n, S, -1)[torch.arange(n), best]
    img = brain.imagine(is_rows, mode=1.0)
    labels = [brain.classifier(P) for P in img["P"]]
    truth = [d.action for d in demos]
    return {"labels": labels, "truth": truth, "is": is_rows.tolist(),
            "loss": kl[torch.arange(n), best].tolist(),
            "accuracy": float(np.mean([a == b for a, b in zip(labels, truth, strict=True)])),
            "wall_s": time.perf_counter() - t0}


def main(argv: list[str] | None = None) -> None:
    ap = Parser(prog="python -m mtrnn.recognize")
    ap.add_argument("--checkpoint", default="outputs/latest")
    ap.add_argument("--demos", default="data/demos")
    a = ap.parse_args(argv)
    guarded(ap.prog, lambda: _main(a))


def _main(a) -> None:
    from mtrnn.plan_app import load_brain
    from robots.demos import load_demos

    brain = load_brain(a.checkpoint)
    demos = load_demos(a.demos, modes=("other",))
    r = recognize(brain, demos)
    for d, lab in zip(demos, r["labels"], strict=True):
        print(f"  {d.action} view {d.view_deg:+4.0f} deg -> {lab}")
    print(f"recognised {sum(a == b for a, b in zip(r['labels'], r['truth'], strict=True))} of "
          f"{len(demos)} demonstrator sequences ({100 * r['accuracy']:.0f}%) in "
          f"{r['wall_s']:.1f} s; learned actions {brain.actions}")


if __name__ == "__main__":
    main()
