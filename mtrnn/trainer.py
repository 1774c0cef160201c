"""Training: TPMs first (on all teaching data), then the MTRNN by BPTT (Arie et al. 2011 Eq 6-10).

Full-batch: every epoch runs all training sequences through the backend's training pass (KL
loss of Eq 6, gradients of Eq 8-10; `mtrnn.backends`: numba on the CPU, split over
`loop.shards` processes, or torch autograd on any device) and takes one optimizer step; with
`loop.distributed` the sequences are split over torchrun's ranks (`mtrnn.distributed`).
`optim.name = sgd` is the paper's plain gradient descent (Eq 7, 10); the default Adam
converges far faster (both, and the clip of the gradients' global norm, in
`mtrnn.optimizers`). A loss that turns NaN/inf or grows past
`diverge_factor` x its first value stops training with a clear error instead of writing
garbage: a checkpoint is written only once the loss of its weights has been computed and found
finite, so the one on disk after a divergence is the last good one. The loop is deterministic,
so a run resumed from a checkpoint ends with the same weights as one that never stopped.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import torch
from tqdm import tqdm

from mtrnn import backends, distributed
from mtrnn.brain import Brain, TPMConfig
from mtrnn.checkpoint import CheckpointError
from mtrnn.classify import ClassifierConfig, PrimitiveClassifier
from mtrnn.data import MODALITIES, NOISY, Batch, action_steps, make_batch
from mtrnn.layout import action_distances, corner_layout
from mtrnn.model import GROUPS, MTRNN, MTRNNConfig, connection_problems
from mtrnn.optimizers import SGD, Adam, clip_grad_norm_
from mtrnn.threads import torch_threads
from robots.demos import Demo
from tpm.som import SOM


def frozen_problems(key: str, connections, biases) -> list[str]:
    """The config check of frozen connections ([target, source] pairs of the model's groups)
    and biases (groups), under the keys `key` and `key`_biases."""
    p = connection_problems(key, connections)
    for g in biases:
        if g not in GROUPS:
            p.append(f"{key}_biases: {g!r} must be one of {', '.join(GROUPS)}")
    return p


@dataclass
class OptimConfig:
    name: str = "adam"          # adam | sgd (the paper's plain gradient descent)
    lr: float = 0.003
    betas: tuple[float, float] = (0.9, 0.999)
    clip: float = 10.0          # global gradient-norm clip; 0 disables
    # the IS table's learning rate is lr times this: slower than the weights, so the rows
    # keep the corner layout's separation (at 1.0 UL's row drifts into UK's basin on some
    # seeds; over seeds 0-7 the worst seed executes 41 of 45 against 31; docs/results.md,
    # *Every seed*)
    is_lr_scale: float = 0.1
    # the rate of a training continued from another run's model (the imitation:
    # `experiment=imitate_rl` sets lr to it, as the pipeline's imitation stage does), per
    # optimizer: Adam's fresh moments at its first-training lr shake the weights and lose the
    # RL region the first model already has; plain gradient descent continues at its own lr
    continue_lr: float = 0.0005
    diverge_factor: float = 100.0
    # connections ([target, source], as model.connections) whose weights, and groups whose
    # biases, the training leaves as they are (`MTRNN.block_masks`; the practice's rounds too).
    # E.g. an imitation that keeps the primitives (Yamashita & Tani 2008: the fast context
    # holds them, the slow one their order): frozen=[[io,fast],[fast,io],[fast,fast]]
    # frozen_biases=[io,fast]; measured over seeds 0-7 and not the default: docs/results.md,
    # *The imitation with the primitives frozen*
    frozen: list[list[str]] = field(default_factory=list)
    frozen_biases: list[str] = field(default_factory=list)


@dataclass
class LoopConfig:
    epochs: int = 1500
    open_ratio: float = 0.7        # share of the real input in the IO input (1: open loop)
    # a schedule (scheduled sampling, Bengio et al. 2015, NeurIPS): the share goes linearly
    # from open_ratio at the first epoch to this at the last, so training ends nearer closed
    # loop; None keeps open_ratio throughout
    open_ratio_final: float | None = None
    # std of Gaussian sensor noise on the P and Vd readings of the training input (scaled
    # units; the targets stay clean; `mtrnn.data.with_input_noise`), drawn into this many
    # variants of the batch that the epochs cycle through. 0: the clean input
    input_noise: float = 0.0
    input_variants: int = 16
    input_noise_on: list[str] = field(default_factory=lambda: list(NOISY))
    # the paper's figure; the first epoch whose training MSE (with the open_ratio feedback)
    # reaches it is reported. summary.json's `mse` is the paper's open-loop MSE after training.
    target_mse: float = 0.000733
    stop_at_target: bool = False   # end training at the first epoch with MSE <= target_mse
    checkpoint_every: int = 250
    log_every: int = 25
    # the batch's rows in this many shards (mtrnn.shards), run in parallel where there are
    # cores: the float sums, and so the model, depend on it and not on the machine. 1: on the
    # 2-core VM two shards were slower (bench/bench_mtrnn.py)
    shards: int = 1
    # data-parallel over the processes torchrun starts (mtrnn.distributed): each rank trains
    # on its share of the sequences and the gradients are all-reduced; rank 0 alone writes
    distributed: bool = False


def open_ratio_at(loop: LoopConfig, epoch: int) -> float:
    """The share of the real input at `epoch` (`LoopConfig.open_ratio_final`'s schedule)."""
    if loop.open_ratio_final is None:
        return loop.open_ratio
    f = min(1.0, epoch / max(1, loop.epochs - 1))
    return loop.open_ratio + (loop.open_ratio_final - loop.open_ratio) * f


class TrainingDiverged(RuntimeError):
    pass


def fit_tpms(demos: list[Demo], cfg: TPMConfig) -> dict[str, SOM]:
    """Train the three maps on all teaching data of both modes (the demonstrator's P is the
    robot's idle home posture, so P's map sees only the robot's own sequences)."""
    maps = {}
    for k in MODALITIES:
        som_cfg = getattr(cfg, k)
        x = np.concatenate([getattr(d, k) for d in demos if not (k == "P" and d.mode == "other")])
        maps[k] = SOM(som_cfg, x.shape[1]).fit(torch.as_tensor(x))
    return maps


def build(demos: list[Demo], tpm_cfg: TPMConfig, model_cfg: MTRNNConfig, dtype=torch.float32,
          clf_cfg: ClassifierConfig | None = None) -> tuple[Brain, Batch]:
    actions = sorted({d.action for d in demos})
    maps = fit_tpms(demos, tpm_cfg)
    model = MTRNN(model_cfg, len(actions)).to(dtype)
    batch = make_batch(demos, maps, actions)
    if model_cfg.is_layout == "corners":
        with torch.no_grad():
            model.IS.copy_(corner_layout(action_distances(batch, len(actions)), model_cfg.n_is,
                                         model_cfg.is_init))
    lengths = {a: action_steps(demos, a) for a in actions}
    own = [d for d in demos if d.mode == "self"]
    x0 = torch.as_tensor(np.mean([batch.q[i, 0].numpy() for i, d in enumerate(demos)
                                  if d.mode == "self"], axis=0))
    clf = PrimitiveClassifier.from_demos(own, clf_cfg or ClassifierConfig())
    brain = Brain(maps, model, actions, clf, lengths, x0)
    return brain, batch


def extend(brain: Brain, demos: list[Demo]) -> Brain:
    """The same brain with an IS row for every action in `demos` it has not learned (Arie et al.
    2011 Sec 3.2.2: training continues from the first model with the new sequences added). New
    rows start where the intention space is emptiest: the point of a grid over the IS
    activations (0.05..0.95 per unit) farthest from every IS already learned (so a new action
    is not born inside an old action's basin); TPMs, weights and the classifier are kept."""
    new = sorted({d.action for d in demos} - set(brain.actions))
    if not new:
        return brain
    old = brain.model
    actions = brain.actions + new
    model = MTRNN(old.cfg, len(actions)).to(brain.dtype)
    with torch.no_grad():
        for (_, p), (_, q) in zip(model.named_parameters(), old.named_parameters(), strict=True):
            if p.shape == q.shape:
                p.copy_(q)
        model.IS[:len(brain.actions)] = old.IS
        g = np.linspace(0.05, 0.95, 19)
        cand = np.stack(np.meshgrid(*[g] * old.cfg.n_is, indexing="ij"), -1).reshape(-1,
                                                                                  old.cfg.n_is)
        taken = list(torch.sigmoid(old.IS).double().numpy())
        for i in range(len(brain.actions), len(actions)):
            d = np.min([np.linalg.norm(cand - t, axis=1) for t in taken], axis=0)
            best = cand[int(np.argmax(d))]
            model.IS[i] = torch.as_tensor(np.log(best / (1 - best)))
            taken.append(best)
    lengths = dict(brain.lengths)
    for a in new:
        lengths[a] = action_steps(demos, a)
    return Brain(brain.maps, model, actions, brain.classifier, lengths, brain.x0)


def optim_params(model: MTRNN) -> list[tuple[str, torch.nn.Parameter]]:
    """Parameters in the optimizer's order (the IS table last, in its own group); checkpoints
    name the optimizer state by this order."""
    return [(n, p) for n, p in model.named_parameters() if n != "IS"] + [("IS", model.IS)]


def make_optimizer(named: list[tuple[str, torch.nn.Parameter]], cfg: OptimConfig,
                   ) -> Adam | SGD:
    groups = [{"params": [p for n, p in named if n != "IS"]},
              {"params": [p for n, p in named if n == "IS"], "lr": cfg.lr * cfg.is_lr_scale}]
    if cfg.name == "adam":
        return Adam(groups, lr=cfg.lr, betas=tuple(cfg.betas))
    if cfg.name == "sgd":
        return SGD(groups, lr=cfg.lr)
    raise ValueError(f"optim.name must be adam or sgd, got {cfg.name!r}")


def _opt_params(opt: Adam | SGD) -> list:
    return [p for g in opt.param_groups for p in g["params"]]


def optimizer_tensors(opt: Adam | SGD, names: list[str]) -> dict[str, torch.Tensor]:
    out = {}
    for name, p in zip(names, _opt_params(opt), strict=True):
        for k, v in opt.state.get(p, {}).items():
            if torch.is_tensor(v):
                out[f"optim.{name}.{k}"] = v
    return out


def restore_optimizer(opt: Adam | SGD, names: list[str], tensors: dict) -> None:
    """Put a checkpoint's `optim.<param>.<key>` tensors back; a moment whose shape is not its
    parameter's, or a parameter with only part of Adam's state, is one CheckpointError naming
    every such tensor."""
    problems, states = [], {}
    for name, p in zip(names, _opt_params(opt), strict=True):
        state = {k.split(".")[-1]: v.clone() if k.endswith(".step") else v.to(p)
                 for k, v in tensors.items() if k.startswith(f"optim.{name}.")}
        if not state:
            continue
        if isinstance(opt, Adam) and set(state) != {"step", "exp_avg", "exp_avg_sq"}:
            problems.append(f"optim.{name} holds {sorted(state)}, Adam needs step, exp_avg, "
                            f"exp_avg_sq")
        for k, v in state.items():
            if k != "step" and v.shape != p.shape:
                problems.append(f"optim.{name}.{k} has shape {tuple(v.shape)}, its parameter "
                                f"{tuple(p.shape)}")
        states[p] = state
    if problems:
        raise CheckpointError("optimizer state does not fit the model: " + "; ".join(problems))
    opt.state.update(states)


def train_loop(brain: Brain, batch: Batch, optim_cfg: OptimConfig, loop: LoopConfig,
               start_epoch: int = 0, opt_tensors: dict | None = None,
               history: dict | None = None,
               on_log: Callable[[int, dict], None] | None = None,
               on_checkpoint: Callable[[int, Adam | SGD, dict], None] | None = None,
               backend: str = "auto", device: str = "cpu") -> dict:
    """Run epochs start_epoch .. loop.epochs-1 with `backend` on `device` (`mtrnn.backends`;
    the model is moved there for the loop and back to the CPU after it). Returns the history
    dict (loss, mse per epoch, first epoch at target MSE, wall time)."""
    model = brain.model
    run = backends.get(backend, device)
    model.to(device)
    try:
        return _loop(brain, batch, optim_cfg, loop, start_epoch, opt_tensors, history, on_log,
                     on_checkpoint, run)
    finally:
        model.to("cpu")


def _loop(brain, batch, optim_cfg, loop, start_epoch, opt_tensors, history, on_log,
          on_checkpoint, run) -> dict:
    model = brain.model
    named = optim_params(model)
    names = [n for n, _ in named]
    params = [p for _, p in named]
    # a weight whose connectivity mask is all zero (W_oo in the paper's model) has a zero
    # gradient: None says so, and spares its optimizer arithmetic (mtrnn.optimizers)
    dead = {n for n, m in model.weight_masks().items() if not m.any()}
    opt = make_optimizer(named, optim_cfg)
    frozen = {n: m.to(getattr(model, n).device) for n, m in
              model.block_masks(optim_cfg.frozen, optim_cfg.frozen_biases).items()}
    held = {n: getattr(model, n).detach()[m].clone() for n, m in frozen.items()}
    if opt_tensors:
        restore_optimizer(opt, names, opt_tensors)
    dt = brain.dtype
    q, mask, mode = batch.q.to(dt), batch.mask.to(dt), batch.mode.to(dt)
    inputs = None if batch.inputs is None else batch.inputs.to(dt)
    h = history or {"loss": [], "mse": [], "epoch_at_target": None, "wall_s": 0.0}
    first_loss = h["loss"][0] if h["loss"] else None
    t0 = time.perf_counter() - h["wall_s"]
    bar = tqdm(range(start_epoch, loop.epochs), initial=start_epoch, total=loop.epochs,
               desc="MTRNN", disable=not sys.stderr.isatty(), leave=False)
    pending = None      # the epoch whose stepped weights await their own loss's check

    def check(epoch: int, loss: float) -> None:
        if not math.isfinite(loss) or loss > optim_cfg.diverge_factor * first_loss:
            raise TrainingDiverged(
                f"epoch {epoch}: loss {loss:.4g} (first {first_loss:.4g}) diverged; lower "
                f"optim.lr (now {optim_cfg.lr}) or set optim.clip (now {optim_cfg.clip})")

    if loop.distributed:
        mine = distributed.rows(q.shape[0], distributed.launched())
        training_pass = distributed.AllReducedPass(run.training_pass(
            model, q[mine], mask[mine], batch.actions[mine], mode[mine], loop.shards,
            inputs=None if inputs is None else inputs[:, mine]))
    else:
        training_pass = run.training_pass(model, q, mask, batch.actions, mode, loop.shards,
                                          inputs=inputs)
    with training_pass as bptt:
        for epoch in bar:
            loss, mse, grads = bptt(open_ratio_at(loop, epoch), epoch)
            if first_loss is None:
                first_loss = loss
            check(epoch, loss)
            # a checkpoint is written once its weights' loss is known to be finite, so the
            # checkpoint on disk is never a diverged one
            if pending is not None and on_checkpoint:
                on_checkpoint(pending, opt, h)
            pending = None
            # the weights that reached the target are kept: no step after it
            done = loop.stop_at_target and mse <= loop.target_mse
            if not done:
                for p, n in zip(params, names, strict=True):
                    p.grad = None if n in dead else grads[n]
                    if n in frozen and p.grad is not None:
                        p.grad = p.grad.masked_fill(frozen[n], 0)
                if optim_cfg.clip > 0:
                    clip_grad_norm_(params, optim_cfg.clip)
                with torch_threads(1):      # elementwise: the same numbers, no thread wake-ups
                    opt.step()
                    # a zero gradient still moves a weight with Adam moments restored from a
                    # checkpoint: the frozen entries are put back as they were
                    for n, mask in frozen.items():
                        getattr(model, n).data[mask] = held[n]
            h["loss"].append(loss)
            h["mse"].append(mse)
            if h["epoch_at_target"] is None and mse <= loop.target_mse:
                h["epoch_at_target"] = epoch
                h["wall_s_at_target"] = time.perf_counter() - t0
            h["wall_s"] = time.perf_counter() - t0
            if on_log and (epoch % loop.log_every == 0 or epoch == loop.epochs - 1):
                on_log(epoch, {"loss": loss, "mse": mse})
            bar.set_postfix(loss=f"{loss:.2f}", mse=f"{mse:.2e}", refresh=False)
            if done:
                if on_checkpoint:
                    on_checkpoint(epoch, opt, h)     # not stepped: its loss was checked
                break
            if (epoch + 1) % loop.checkpoint_every == 0 or epoch == loop.epochs - 1:
                pending = epoch
        if pending is not None:
            last = pending + 1          # the last step's loss
            check(last, bptt(open_ratio_at(loop, last), last)[0])
            if on_checkpoint:
                on_checkpoint(pending, opt, h)
    return h


def final_mse(brain: Brain, batch: Batch) -> tuple[float, dict[str, float]]:
    """The paper's MSE with the trained weights, overall and per modality."""
    from mtrnn.data import mse_by_modality

    dt = brain.dtype
    with torch.no_grad():
        _, mse, _ = backends.loss_and_grads(brain.model, batch.q.to(dt), batch.mask.to(dt),
                                            batch.actions, batch.mode.to(dt))
        out = brain.model.open_loop(brain.model.IS[batch.actions], batch.mode.to(dt),
                                    batch.q.to(dt))
    return mse, mse_by_modality(out["y_o"].double(), batch, brain.sizes)
