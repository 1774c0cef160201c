"""The training run behind `train.py`: structured config, run directory, logs, checkpoints.

Hydra composes `conf/train.yaml` with these dataclasses as its schema, so a misspelt key or a
value of the wrong type fails before anything runs. `run(cfg, run_dir)` is plain Python.
"""

from __future__ import annotations

import os
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np
import torch

from apps.pipeline import PipelineConfig, continue_pipeline
from mtrnn import distributed
from mtrnn.backends import backend_problems, device_problems, resolve
from mtrnn.brain import Brain, TPMConfig
from mtrnn.checkpoint import CheckpointError, json_path
from mtrnn.corrective import CorrectiveConfig, act_taught, corrective_batch, tally
from mtrnn.data import MODALITIES, NOISY, make_batch, with_input_noise
from mtrnn.execute import (
    DECODE,
    FEEDBACK,
    LEAD,
    NOISE,
    decode_problems,
    feedback_problems,
    format_table,
    success_table,
)
from mtrnn.model import MTRNNConfig
from mtrnn.practice import PracticeConfig, practise
from mtrnn.threads import torch_threads
from mtrnn.trainer import (
    LoopConfig,
    OptimConfig,
    TrainingDiverged,
    build,
    extend,
    final_mse,
    frozen_problems,
    optim_params,
    optimizer_tensors,
    train_loop,
)
from robots.demos import MODES, load_folders, npz_bytes
from robots.env import OFFSET_CM, placement_problems
from robots.outcome import ACTIONS
from runio.atomic import write_bytes, write_json
from runio.checks import is_int, is_real, nonfinite, show
from runio.cli import append_log
from runio.process import flush_denormals


@dataclass
class DataConfig:
    root: str = "data/demos"
    actions: list[str] = field(default_factory=lambda: ["RK", "UK", "UL"])
    modes: list[str] = field(default_factory=lambda: ["self", "other"])
    # actions learned only by watching: their self-mode sequences are left out of training
    observe_only: list[str] = field(default_factory=list)
    # more folders of sequences, added to root's with the same selection; a relative path is
    # taken from root's parent, so `demos_setdown` is data/demos_setdown beside data/demos (the
    # imitation adds the robot's UL with a displaced U: conf/experiment/imitate_rl.yaml)
    extra: list[str] = field(default_factory=list)

    def beside_root(self, name: str) -> Path:
        """Where an `extra` folder is: `name` taken from root's parent."""
        return Path(self.root).parent / name

    def roots(self) -> list[Path]:
        """`root`, then the `extra` folders."""
        return [Path(self.root), *map(self.beside_root, self.extra)]


@dataclass
class EvalConfig:
    is_map_n: int = 21
    execute: bool = True
    offsets: list[float] = field(default_factory=lambda: [-2.0, -1.0, 0.0, 1.0, 2.0])
    trials: int = 3
    noise: float = NOISE     # sensor and actuator noise of the trials (mtrnn.execute)
    # name every demonstrator sequence by the intention evidence (mtrnn.evidence); the
    # unlearned actions' count as right when called novel
    recognize: bool = True
    lead: float = LEAD       # servo-lag lead of executed arm targets (mtrnn.execute; 0: none)
    # share of the real P, Vd, Vv codes in the input while acting (mtrnn.execute.FEEDBACK)
    feedback: list[float] = field(default_factory=lambda: list(FEEDBACK))
    decode: str = DECODE     # how the predicted P code becomes the arm target (mtrnn.execute)


@dataclass
class TrainApp:
    name: str = "train"
    seed: int = 0
    resume: bool = False
    resume_dir: str | None = None   # default for resume=true: outputs/latest
    init_from: str | None = None    # continue training a finished run (e.g. outputs/latest)
    dtype: str = "float32"
    # where the training pass runs (mtrnn.backends): auto is numba on the CPU, torch
    # (autograd) on any other device; the trained model is brought back to the CPU
    backend: str = "auto"
    device: str = "cpu"
    # torch threads for the whole run: float sums (and so the trained model) depend on the
    # thread count, so it is fixed rather than taken from the machine (see README)
    threads: int = 2
    data: DataConfig = field(default_factory=DataConfig)
    tpm: TPMConfig = field(default_factory=TPMConfig)
    model: MTRNNConfig = field(default_factory=MTRNNConfig)
    optim: OptimConfig = field(default_factory=OptimConfig)
    loop: LoopConfig = field(default_factory=LoopConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    # after training: act out each taught self-mode sequence and train on the readings as
    # input, the teacher's codes the targets (mtrnn.corrective); the imitation never does
    corrective: CorrectiveConfig = field(default_factory=CorrectiveConfig)
    # after training: act out the data.observe_only actions, keep the runs that worked and
    # train on them (mtrnn.practice; experiment=imitate_rl practises 4 rounds)
    practice: PracticeConfig = field(default_factory=PracticeConfig)
    # then imitate and plan in the same job (apps.pipeline; experiment=pipeline)
    pipeline: PipelineConfig = field(default_factory=PipelineConfig)
    # a figure of summary.json the command returns to Hydra's sweeper (hydra/sweeper=optuna,
    # experiment=tune), a dotted path such as mse or pipeline.headline.imitated_RL; "": none
    objective: str = ""


def validate(cfg: TrainApp) -> list[str]:
    """Every problem of a training config, each naming its key (checked before Hydra makes a
    run directory: `runio.overrides.check_overrides`, and again by `run`)."""
    problems = nonfinite(cfg)
    if problems:
        return problems
    problems += [f"model.{p}" for p in cfg.model.validate()]
    if cfg.optim.name not in ("adam", "sgd"):
        problems.append(f"optim.name must be adam or sgd, got {cfg.optim.name!r}")
    if not 0 < cfg.optim.lr <= 10:
        problems.append(f"optim.lr must be in (0, 10], got {cfg.optim.lr}")
    if not 0 < cfg.optim.continue_lr <= 10:
        problems.append(f"optim.continue_lr must be in (0, 10], got {cfg.optim.continue_lr}")
    if not all(0 <= b < 1 for b in cfg.optim.betas):
        problems.append(f"optim.betas must be in [0, 1), got {list(cfg.optim.betas)}")
    if cfg.optim.clip < 0:
        problems.append(f"optim.clip must be >= 0 (0: off), got {cfg.optim.clip}")
    if cfg.optim.is_lr_scale < 0:
        problems.append(f"optim.is_lr_scale must be >= 0, got {cfg.optim.is_lr_scale}")
    if cfg.optim.diverge_factor <= 1:
        problems.append(f"optim.diverge_factor must be > 1, got {cfg.optim.diverge_factor}")
    problems += frozen_problems("optim.frozen", cfg.optim.frozen, cfg.optim.frozen_biases)
    if not 0 <= cfg.loop.open_ratio <= 1:
        problems.append(f"loop.open_ratio must be in [0, 1], got {cfg.loop.open_ratio}")
    if not 0 <= cfg.loop.input_noise <= 0.5:
        problems.append(f"loop.input_noise must be in [0, 0.5] (scaled units), got "
                        f"{cfg.loop.input_noise}")
    bad = sorted(set(cfg.loop.input_noise_on) - set(NOISY))
    if bad:
        problems.append(f"loop.input_noise_on has {bad}; the noisy readings are "
                        f"{', '.join(NOISY)}")
    if cfg.loop.input_variants < 1:
        problems.append(f"loop.input_variants must be >= 1, got {cfg.loop.input_variants}")
    if cfg.loop.open_ratio_final is not None and not 0 <= cfg.loop.open_ratio_final <= 1:
        problems.append(f"loop.open_ratio_final must be in [0, 1] or null, got "
                        f"{cfg.loop.open_ratio_final}")
    for k in ("epochs", "shards", "checkpoint_every", "log_every"):
        if getattr(cfg.loop, k) < 1:
            problems.append(f"loop.{k} must be >= 1, got {getattr(cfg.loop, k)}")
    if cfg.loop.target_mse <= 0:
        problems.append(f"loop.target_mse must be > 0, got {cfg.loop.target_mse}")
    if not cfg.data.actions:
        problems.append("data.actions is empty")
    bad = [a for a in cfg.data.actions if a not in ACTIONS]
    if bad:
        problems.append(f"data.actions has unknown actions {bad}; known: {', '.join(ACTIONS)}")
    bad = [m for m in cfg.data.modes if m not in MODES]
    if bad or not cfg.data.modes:
        problems.append(f"data.modes must be some of {', '.join(MODES)}, got {cfg.data.modes}")
    bad = [a for a in cfg.data.observe_only if a not in cfg.data.actions]
    if bad:
        problems.append(f"data.observe_only {bad} must also be in data.actions")
    if cfg.resume and cfg.init_from:
        problems.append("resume and init_from exclude each other")
    for k in MODALITIES:
        problems += getattr(cfg.tpm, k).validate(f"tpm.{k}")
    ev = cfg.eval
    problems += feedback_problems("eval.feedback", ev.feedback)
    problems += decode_problems("eval.decode", ev.decode)
    problems += placement_problems("eval.offsets", ev.offsets, OFFSET_CM)
    if ev.is_map_n < 2 or ev.is_map_n > 101:
        problems.append(f"eval.is_map_n must be in 2..101, got {ev.is_map_n}")
    if not 1 <= ev.trials <= 1000:
        problems.append(f"eval.trials must be in 1..1000, got {ev.trials}")
    if not 0 <= ev.noise <= 0.5:
        problems.append(f"eval.noise must be in [0, 0.5] (scaled units), got {ev.noise}")
    if not 0 <= ev.lead <= 2:
        problems.append(f"eval.lead must be in [0, 2], got {ev.lead}")
    if not 1 <= cfg.threads <= 256:
        problems.append(f"threads must be in 1..256, got {cfg.threads}")
    for key, seed in (("seed", cfg.seed), ("model.seed", cfg.model.seed)):
        if seed < 0:
            problems.append(f"{key} must be >= 0, got {seed}")
    units = tuple(getattr(cfg.tpm, k).rows * getattr(cfg.tpm, k).cols for k in MODALITIES)
    if tuple(cfg.model.io_groups) != units:
        problems.append(f"model.io_groups {list(cfg.model.io_groups)} must be the TPMs' units "
                        f"(rows x cols of tpm.P, tpm.Vd, tpm.Vv: {list(units)})")
    if not (Path(cfg.data.root) / "index.json").is_file():
        problems.append(f"data.root {cfg.data.root!r}: no demonstrations there (no index.json;"
                        " record them with `python -m robots.record`)")
    problems += extra_problems("data.extra", cfg.data, cfg.data.extra)
    if cfg.loop.shards > 64:
        problems.append(f"loop.shards must be <= 64, got {cfg.loop.shards}")
    for key in ("init_from", "resume_dir"):
        src = getattr(cfg, key)
        if src and not json_path(src).is_file():
            problems.append(f"{key} {src!r}: no checkpoint there")
    if cfg.dtype not in ("float32", "float64"):
        problems.append(f"dtype must be float32 or float64, got {cfg.dtype!r}")
    problems += cfg.pipeline.validate()
    problems += cfg.practice.validate()
    problems += cfg.corrective.validate()
    if cfg.corrective.rounds:
        for other, why in ((cfg.resume, "resume (resume the training, then correct it with "
                                        "init_from)"),
                           (cfg.loop.distributed, "loop.distributed"),
                           (cfg.init_from, "init_from (the first training's stage: the "
                                           "imitation's closed-loop stage is the practice)")):
            if other:
                problems.append(f"corrective.rounds > 0 and {why} exclude each other")
    if cfg.practice.rounds:
        if not cfg.data.observe_only:
            problems.append("practice.rounds > 0 practises the actions learned only by "
                            "watching (data.observe_only), and there are none")
        if cfg.resume:
            problems.append("practice.rounds > 0 and resume exclude each other (resume the "
                            "training, then practise from it with init_from)")
        if cfg.loop.distributed:
            problems.append("practice.rounds > 0 and loop.distributed exclude each other")
    if cfg.pipeline.enabled and cfg.pipeline.imitate:
        problems += extra_problems("pipeline.imitate_extra", cfg.data, cfg.pipeline.imitate_extra)
    if cfg.pipeline.enabled and cfg.resume:
        problems.append("pipeline.enabled and resume exclude each other (resume the stage's "
                        "own run instead)")
    problems += device_problems("device", cfg.device)
    problems += distributed_problems(cfg)
    problems += backend_problems("backend", cfg.backend, cfg.device)
    if cfg.loop.shards > 1 and resolve(cfg.backend, cfg.device) != "numba" \
            and not backend_problems("backend", cfg.backend, cfg.device):
        problems.append(f"loop.shards {cfg.loop.shards} splits the batch over processes of the "
                        "numba backend; the torch backend runs it whole (loop.shards=1)")
    return problems


def extra_problems(key: str, data: DataConfig, extra: list[str]) -> list[str]:
    """The check of `extra` data folders (`DataConfig.extra`'s rule) named under `key`."""
    out = []
    for i, name in enumerate(extra):
        root = data.beside_root(name)
        if not (root / "index.json").is_file():
            out.append(f"{key}[{i}] {name!r}: no demonstrations in {str(root)!r} (no index.json;"
                       " record them with `python -m robots.record corpus=...`)")
        elif root.resolve() == Path(data.root).resolve():
            out.append(f"{key}[{i}] {name!r} is data.root itself")
    return out


def distributed_problems(cfg: TrainApp) -> list[str]:
    """What keeps `loop.distributed` (or its absence) from fitting how the process started."""
    ranks = distributed.launched()
    if not cfg.loop.distributed:
        if ranks is not None and ranks.world > 1:
            return [f"started as one of {ranks.world} processes (torchrun) but loop.distributed "
                    "is false: each would train alone (add loop.distributed=true)"]
        return []
    problems = distributed.env_problems()
    if cfg.pipeline.enabled:
        problems.append("loop.distributed and pipeline.enabled exclude each other (run the "
                        "pipeline's stages one by one)")
    return problems


def point_latest(outputs: Path, run_dir: Path) -> None:
    """outputs/latest -> run_dir, replaced atomically."""
    outputs.mkdir(parents=True, exist_ok=True)
    link = outputs / "latest"
    tmp = outputs / f".latest-{os.getpid()}"
    if tmp.is_symlink() or tmp.exists():
        tmp.unlink()
    tmp.symlink_to(os.path.relpath(run_dir, outputs))
    os.replace(tmp, link)


def run(cfg: TrainApp, run_dir: Path, outputs: Path | None = None, log=print) -> dict:
    problems = validate(cfg)
    if problems:
        raise ValueError("; ".join(problems))
    run_dir = Path(run_dir)
    ranks, device = distributed.init(cfg.device) if cfg.loop.distributed else (None, cfg.device)
    writes = ranks is None or ranks.writes
    if not writes:
        log = _quiet
    torch.set_num_threads(cfg.threads)
    flush_denormals()
    torch.manual_seed(cfg.seed)
    dtype = getattr(torch, cfg.dtype)
    demos = [d for d in load_folders(cfg.data.roots(), actions=tuple(cfg.data.actions),
                                     modes=tuple(cfg.data.modes))
             if not (d.mode == "self" and d.action in cfg.data.observe_only)]
    ckpt = run_dir / "checkpoint"
    resume_tensors, resume_meta, init_from = None, None, None
    if cfg.resume:
        src = Path(cfg.resume_dir) if cfg.resume_dir else (outputs or run_dir.parent) / "latest"
        brain, resume_tensors, resume_meta = Brain.load(src.resolve() / "checkpoint",
                                                        expect=cfg.model)
        problems = resume_problems(resume_meta, cfg, brain, demos)
        if problems:      # before anything is written into the resumed run's folder
            raise CheckpointError(f"{src.resolve() / 'checkpoint.json'}: cannot resume: "
                                  + "; ".join(problems))
        run_dir = src.resolve()
        ckpt = run_dir / "checkpoint"
        batch = make_batch(demos, brain.maps, brain.actions)  # codes from the saved maps
        if writes:
            log = _also_into(run_dir / "train.log", log)
        log(f"resuming {run_dir} at epoch {resume_meta['epoch'] + 1}")
    elif cfg.init_from:
        src = Path(cfg.init_from)
        src = src / "checkpoint" if (src / "checkpoint.json").exists() else src
        init_from = str(src.resolve().parent)     # the run continued (outputs/latest resolved)
        base, _, _ = Brain.load(src.resolve(), expect=cfg.model)
        brain = extend(base, demos)
        batch = make_batch(demos, brain.maps, brain.actions)
        log(f"continuing {src.resolve()} ({base.actions}) with {brain.actions}; "
            f"{len(demos)} sequences")
    else:
        t_tpm = time.perf_counter()
        brain, batch = build(demos, cfg.tpm, cfg.model, dtype)
        log(f"TPMs trained in {time.perf_counter() - t_tpm:.1f} s; {len(demos)} sequences, "
            f"actions {brain.actions}")
    batch = _noisy_input(cfg, batch, demos, brain)
    if ranks is not None:
        distributed.broadcast_([*brain.model.parameters(), batch.q, batch.mask,
                                *([] if batch.inputs is None else [batch.inputs])])
        log(f"data-parallel over {ranks.world} ranks: {len(distributed.rows(len(demos), ranks))}"
            f" of {len(demos)} sequences on rank 0")
    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(run_dir / "tb")) if writes else None

    def on_log(epoch, d):
        writer.add_scalar("train/loss", d["loss"], epoch)
        writer.add_scalar("train/mse", d["mse"], epoch)

    saved = {"epoch": resume_meta["epoch"] if resume_meta else None}

    def on_checkpoint(epoch, opt, history):
        brain.save(ckpt, optimizer_tensors(opt, [n for n, _ in optim_params(brain.model)]),
                   {"epoch": epoch, "history": history, "config": asdict(cfg)})
        saved["epoch"] = epoch

    start = 0
    opt_t, history = None, None
    if resume_meta is not None:
        start = resume_meta["epoch"] + 1
        opt_t = {k: v for k, v in resume_tensors.items() if k.startswith("optim.")}
        history = resume_meta["history"]
    try:
        history = train_loop(brain, batch, cfg.optim, cfg.loop, start, opt_t, history,
                             on_log if writes else None, on_checkpoint if writes else None,
                             cfg.backend, device)
    except TrainingDiverged as e:
        if writer:
            writer.close()
        kept = (f"the last good checkpoint, epoch {saved['epoch']}, is kept in {ckpt}"
                if saved["epoch"] is not None else "no checkpoint was written")
        raise TrainingDiverged(f"{e}; {kept}") from None
    finally:
        if ranks is not None:
            distributed.close()
    if not writes:          # rank 0 evaluates and writes
        return {"rank": ranks.rank, "epochs": len(history["loss"]), "loss": history["loss"][-1]}
    corrective = _correct(cfg, brain, batch, demos, device, log, writer) \
        if cfg.corrective.rounds else None
    practice = _practise(cfg, brain, demos, device, run_dir, log, writer) \
        if cfg.practice.rounds else None
    # a model changed after its epochs is saved once, saying by what (resume refuses it)
    after = {**({"corrective": {"rounds": cfg.corrective.rounds}} if corrective else {}),
             **({"practice": {"rounds": cfg.practice.rounds, "kept": practice["kept"]}}
                if practice else {})}
    if after:
        brain.save(ckpt, None, {"epoch": len(history["loss"]) - 1, "history": history,
                                "config": asdict(cfg), **after})
    mse, by_mod = final_mse(brain, batch)
    log(f"trained {len(history['loss'])} epochs in {history['wall_s']:.1f} s "
        f"({resolve(cfg.backend, cfg.device)} backend on {cfg.device}): MSE {mse:.6f} "
        f"(paper 0.000733; first reached at epoch {history['epoch_at_target']})")
    summary = {
        "mse": mse, "mse_by_modality": by_mod, "epochs": len(history["loss"]),
        "wall_s": history["wall_s"], "epoch_at_target": history["epoch_at_target"],
        "wall_s_at_target": history.get("wall_s_at_target"),
        "target_mse": cfg.loop.target_mse, "actions": brain.actions,
        "sequences": len(demos), "data": [str(r) for r in cfg.data.roots()],
        "backend": resolve(cfg.backend, cfg.device), "device": cfg.device, "dtype": cfg.dtype,
        "init_from": init_from,
        "distributed": {"ranks": ranks.world, "backend": distributed.backend_for(device)}
        if ranks else None,
        "is": {a: brain.is_of(a).tolist() for a in brain.actions},
        "tpm": {k: {"quantisation_error": brain.maps[k].quantisation_error(x),
                    "topographic_error": brain.maps[k].topographic_error(x)}
                for k, x in _tpm_data(demos).items()},
        "corrective": corrective,
        "practice": practice,
    }
    summary.update(evaluate(brain, demos, cfg.eval, writer, run_dir, log,
                            step=len(history["loss"])))
    writer.add_hparams({"lr": cfg.optim.lr, "optim": cfg.optim.name, "epochs": cfg.loop.epochs,
                        "open_ratio": cfg.loop.open_ratio, "seed": cfg.seed},
                       {"hparam/mse": mse, "hparam/is_map_x": summary["is_map"]["share"]["X"]},
                       run_name=".")
    writer.close()
    if cfg.pipeline.enabled:
        summary["pipeline"] = continue_pipeline(cfg, run_dir, summary, run, log)
    write_json(run_dir / "summary.json", summary)
    if outputs is not None:
        point_latest(outputs, run_dir)
    return summary



def resume_problems(meta: dict, cfg: TrainApp, brain: Brain, demos) -> list[str]:
    """What keeps a checkpoint from being resumed by `cfg` (its training state, its optimizer,
    the sequences' actions)."""
    p = []
    epoch, h = meta.get("epoch"), meta.get("history")
    if meta.get("corrective"):
        p.append("it was corrected after its training (corrective.rounds): resume the "
                 "training it started from instead")
    if meta.get("practice"):
        p.append("it was practised after its training (practice.rounds): resume the training "
                 "it started from instead")
    if not (is_int(epoch) and epoch >= 0):
        p.append(f"'epoch' must be an integer >= 0, got {show(epoch)} (a checkpoint not "
                 "written by training)")
    if not isinstance(h, dict):
        p.append("no training 'history' (a checkpoint not written by training)")
    elif is_int(epoch):
        for k in ("loss", "mse"):
            v = h.get(k)
            if not (isinstance(v, list) and len(v) == epoch + 1 and all(map(is_real, v))):
                p.append(f"history.{k} must be {epoch + 1} finite numbers")
        if not is_real(h.get("wall_s")):
            p.append("history.wall_s must be a number")
        if not (h.get("epoch_at_target") is None or is_int(h["epoch_at_target"])):
            p.append("history.epoch_at_target must be an epoch or null")
    if is_int(epoch) and epoch + 1 >= cfg.loop.epochs:
        p.append(f"it has trained {epoch + 1} epochs, loop.epochs is {cfg.loop.epochs}: "
                 "nothing to resume (raise loop.epochs)")
    was = (meta.get("config") or {}).get("optim", {}).get("name") \
        if isinstance(meta.get("config"), dict) else None
    if was is not None and was != cfg.optim.name:
        p.append(f"it was trained with optim {was!r}, the config says {cfg.optim.name!r}")
    other = sorted({d.action for d in demos} - set(brain.actions))
    if other:
        p.append(f"the sequences hold actions {other} it has not learned ({brain.actions})")
    return p


def _noisy_input(cfg: TrainApp, batch, demos, brain: Brain):
    """`batch` with `loop.input_noise`'s noisy input variants where it is set
    (`mtrnn.data.with_input_noise`), else as it is."""
    if cfg.loop.input_noise <= 0:
        return batch
    return with_input_noise(batch, demos, brain.maps, cfg.loop.input_noise,
                            cfg.loop.input_variants, cfg.model.seed,
                            tuple(cfg.loop.input_noise_on))


def _correct(cfg: TrainApp, brain: Brain, batch, demos, device, log, writer) -> dict:
    """`cfg.corrective.rounds` rounds of corrective training (`mtrnn.corrective`): each acts
    out every taught self-mode sequence and trains `corrective.epochs` at `optim.continue_lr`
    with the runs' readings as input (`run` saves the corrected model). Returns summary.json's
    `corrective`."""
    cc, ev = cfg.corrective, cfg.eval
    optim = replace(cfg.optim, lr=cfg.optim.continue_lr)
    loop = replace(cfg.loop, epochs=cc.epochs, stop_at_target=False)
    t0 = time.perf_counter()
    rounds = []
    for r in range(cc.rounds):
        runs = act_taught(brain, demos, cc, r, ev.noise, tuple(ev.feedback), ev.lead, ev.decode)
        got = tally(demos, runs)
        h = train_loop(brain, corrective_batch(batch, demos, brain, runs, cc.trials, cc.clean),
                       optim, loop, backend=cfg.backend, device=device)
        rounds.append({"round": r, "succeeded": {a: n[0] for a, n in got.items()},
                       "runs": {a: n[1] for a, n in got.items()}, "mse": h["mse"][-1],
                       "wall_s": h["wall_s"]})
        for a, (ok, n) in got.items():
            writer.add_scalar(f"corrective/{a}_success", ok / n, r + 1)
        log(f"corrective round {r + 1}/{cc.rounds}: own runs "
            + ", ".join(f"{a} {ok}/{n}" for a, (ok, n) in got.items())
            + f"; trained {cc.epochs} epochs on their readings (MSE {h['mse'][-1]:.6f})")
    out = {"rounds": rounds, "wall_s": time.perf_counter() - t0}
    log(f"corrective training: {cc.rounds} rounds in {out['wall_s']:.1f} s")
    return out


def _practise(cfg: TrainApp, brain: Brain, demos, device, run_dir: Path, log, writer) -> dict:
    """`cfg.practice.rounds` rounds of practice of `data.observe_only` (`mtrnn.practice`), each
    followed by `practice.epochs` of training on `demos` plus the kept runs, the IS table
    frozen; the kept runs are written to <run>/practice/ (`run` saves the practised model).
    Returns summary.json's `practice`."""
    pc, ev = cfg.practice, cfg.eval
    optim = replace(cfg.optim, is_lr_scale=0.0)
    t0 = time.perf_counter()

    def train(kept, epochs):
        rows = demos + kept
        batch = _noisy_input(cfg, make_batch(rows, brain.maps, brain.actions), rows, brain)
        train_loop(brain, batch, optim, replace(cfg.loop, epochs=epochs, stop_at_target=False),
                   backend=cfg.backend, device=device)

    kept, rounds = practise(brain, list(cfg.data.observe_only), pc, train, log, ev.noise,
                            tuple(ev.feedback), ev.lead, ev.decode, ev.is_map_n)
    for rep in rounds:
        for a, n in rep["succeeded"].items():
            writer.add_scalar(f"practice/{a}_success", n / rep["runs"][a], rep["round"] + 1)
        writer.add_scalar("practice/is_map_x", rep["is_map_x"], rep["round"] + 1)
    folder = run_dir / "practice"
    folder.mkdir(parents=True, exist_ok=True)
    for d in kept:
        write_bytes(folder / d.file, npz_bytes(d.arrays))
    out = {"rounds": rounds, "kept": [d.file for d in kept], "folder": "practice",
           "wall_s": time.perf_counter() - t0}
    log(f"practised {len(rounds)} rounds in {out['wall_s']:.1f} s; {len(kept)} runs kept "
        f"in {folder}")
    return out


def _quiet(msg: str) -> None:
    """The log of a rank other than 0: rank 0 says it all."""


def _also_into(path: Path, log):
    """`log`, with each line also appended, after its time, to `path`: a resumed run's own
    train.log (the command's log is in the directory Hydra made for the command)."""
    def both(msg: str) -> None:
        log(msg)
        append_log(path, msg)
    return both


def _tpm_data(demos) -> dict:
    return {k: torch.as_tensor(np.concatenate([getattr(d, k) for d in demos
                                               if not (k == "P" and d.mode == "other")]))
            for k in MODALITIES}


def evaluate(brain: Brain, demos, ev: EvalConfig, writer, run_dir, log=print,
             step: int = 0) -> dict:
    """The trained model's figures and checks, then its executed trials (`success_table`).
    The checks run on one torch thread: small ops that gain nothing from two (measured on two
    models: the same IS map, imagery and recognition in 5.7 and 7.4 s against 7.5 and 9.6 s
    on two threads). Running them beside the trials' workers was slower on two cores."""
    with torch_threads(1):
        out = _inspect(brain, demos, ev, writer, run_dir, log, step)
    if ev.execute:
        table = success_table(brain, brain.actions, tuple(ev.offsets), ev.trials, ev.noise,
                              feedback=tuple(ev.feedback), lead=ev.lead, decode=ev.decode)
        out["execution"] = {a: {"ok": r["ok"], "runs": r["runs"]} for a, r in table.items()}
        log("executed in the simulator (seeded noise):\n" + format_table(table))
    return out


def _inspect(brain: Brain, demos, ev: EvalConfig, writer, run_dir, log, step: int) -> dict:
    """The checks of the trained model; TensorBoard gets them at `step` (the epochs trained),
    so a resumed run's evaluation is beside, not over, the earlier one."""
    from mtrnn.figures import log_figure, retina_strip, time_courses
    from mtrnn.ismap import figure, is_map

    out = {}
    m = is_map(brain, ev.is_map_n)
    out["is_map"] = {"n": m["n"], "share": m["share"]}
    log("IS map shares: " + ", ".join(f"{k} {100 * v:.1f}%" for k, v in m["share"].items()))
    log_figure(writer, "is_map", figure(m), run_dir, step)
    log_figure(writer, "time_courses", time_courses(brain, demos), run_dir, step)
    labels = {}
    for a in brain.actions:
        img = brain.imagine(brain.is_of(a)[None], steps=brain.lengths[a])
        labels[a] = brain.classifier(img["P"][0])
        own = [d for d in demos if d.action == a and d.mode == "self" and d.offset_cm == 0]
        if own:
            writer.add_image(f"retina/{a}_imagined_top_real_bottom",
                             retina_strip(img["Vv"][0], own[0].Vv), step)
    out["imagery_labels"] = labels
    log("closed-loop imagery from each learned IS: "
        + ", ".join(f"{a} -> {lab}" for a, lab in labels.items()))
    emb = torch.stack([brain.is_of(d.action) for d in demos]).float()
    writer.add_embedding(emb, metadata=[f"{d.action} {d.mode}" for d in demos], tag="IS",
                         global_step=step)
    others = [d for d in demos if d.mode == "other"]
    if ev.recognize and others:
        from mtrnn.recognize import recognize
        r = recognize(brain, others)
        out["recognition"] = {"accuracy": r["accuracy"], "labels": r["labels"],
                              "truth": r["truth"], "switch_gain": r["switch_gain"],
                              "method": r["method"], "wall_s": r["wall_s"]}
        log(f"recognition by the intention evidence: {100 * r['accuracy']:.0f}% of "
            f"{len(others)} demonstrator sequences ({r['wall_s']:.1f} s)")
    return out


__all__ = ["TrainApp", "run", "CheckpointError"]
