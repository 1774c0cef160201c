"""train.py's run: summary, checkpoints (atomic, validated), resume, TensorBoard, config errors."""

import json
import re
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import torch

from apps.train import DataConfig, EvalConfig, TrainApp, run
from mtrnn.brain import Brain
from mtrnn.checkpoint import CheckpointError
from mtrnn.model import MTRNNConfig
from mtrnn.trainer import LoopConfig, OptimConfig
from robots.demos import DemoError

ROOT = Path(__file__).resolve().parent.parent


def quick(epochs=20, **kw) -> TrainApp:
    return TrainApp(
        data=DataConfig(root=str(ROOT / "data/demos")),
        loop=LoopConfig(epochs=epochs, checkpoint_every=10, log_every=5),
        eval=EvalConfig(is_map_n=4, execute=False, recognize=False), **kw)


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("outputs")
    run_dir = out / "a"
    summary = run(quick(), run_dir, outputs=out, log=lambda *_: None)
    return out, run_dir, summary


def test_summary_and_latest(first_run):
    out, run_dir, summary = first_run
    on_disk = json.loads((run_dir / "summary.json").read_text())
    assert on_disk == json.loads(json.dumps(summary))
    for key in ("mse", "mse_by_modality", "epochs", "wall_s", "is", "is_map", "tpm"):
        assert key in on_disk
    assert set(on_disk["is"]) == {"RK", "UK", "UL"}
    assert (out / "latest").resolve() == run_dir.resolve()


def test_same_seed_same_numbers(first_run, tmp_path):
    _, _, summary = first_run
    again = run(quick(), tmp_path / "b", log=lambda *_: None)
    for k in ("mse", "mse_by_modality", "is", "is_map"):
        assert again[k] == summary[k], k


def test_resume_ends_with_the_same_weights(tmp_path):
    straight = tmp_path / "straight"
    run(quick(epochs=30), straight, log=lambda *_: None)
    part = tmp_path / "part"
    run(quick(epochs=20), part, log=lambda *_: None)
    run(replace(quick(epochs=30), resume=True, resume_dir=str(part)), tmp_path / "ignored",
        log=lambda *_: None)
    a, _, _ = Brain.load(straight / "checkpoint")
    b, _, meta = Brain.load(part / "checkpoint")
    assert meta["epoch"] == 29
    assert "resuming" in (part / "train.log").read_text()   # the resumed run's own log
    for (n, p), (_, q) in zip(a.model.named_parameters(), b.model.named_parameters(),
                              strict=True):
        assert torch.equal(p, q), n


def test_tensorboard_has_the_map(first_run):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    _, run_dir, _ = first_run
    acc = EventAccumulator(str(run_dir / "tb"), size_guidance={"images": 0})
    acc.Reload()
    tags = acc.Tags()
    assert "is_map" in tags["images"] and "time_courses" in tags["images"]
    assert "train/loss" in tags["scalars"] and len(acc.Scalars("train/mse")) >= 4


def test_corrupt_checkpoint_is_refused_and_kept(first_run, tmp_path):
    _, run_dir, _ = first_run
    import shutil

    d = tmp_path / "c"
    shutil.copytree(run_dir, d)
    st = d / json.loads((d / "checkpoint.json").read_text())["safetensors"]
    st.write_bytes(st.read_bytes()[:1000])
    before = st.read_bytes()
    with pytest.raises(CheckpointError, match="truncated or corrupt"):
        Brain.load(d / "checkpoint")
    assert st.read_bytes() == before
    (d / "checkpoint.json").write_text("{")
    with pytest.raises(CheckpointError, match="not valid JSON"):
        Brain.load(d / "checkpoint")


def test_other_model_size_is_refused(first_run):
    _, run_dir, _ = first_run
    with pytest.raises(CheckpointError, match="another model size.*n_fast"):
        Brain.load(run_dir / "checkpoint", expect=MTRNNConfig(n_fast=64))


def test_bad_values_fail_before_training(tmp_path):
    with pytest.raises(ValueError, match=r"optim.lr must be in \(0, 10\].*unknown actions"
                                         r".*eval.feedback.*eval.decode must be one of "
                                         "inverse, mean, got 'max'"):
        cfg = quick()
        cfg.optim.lr = -1
        cfg.data.actions = ["RK", "ZZ"]
        cfg.eval.feedback = [0.5, 1.5]
        cfg.eval.decode = "max"
        run(cfg, tmp_path / "x", log=lambda *_: None)
    assert not (tmp_path / "x").exists()


def test_frozen_connections_name_the_models_groups():
    """`optim.frozen` takes [target, source] pairs and `optim.frozen_biases` groups of the
    model (io, fast, slow); every bad entry is named in the config's one message."""
    from apps.train import validate

    cfg = quick(optim=OptimConfig(frozen=[["io", "fast"], ["fast", "brain"], ["slow"]],
                                  frozen_biases=["fast", "IO"]))
    assert [p.split(":")[0] for p in validate(cfg)] == [
        "optim.frozen", "optim.frozen", "optim.frozen_biases"]
    assert "['fast', 'brain'] must be [target, source]" in validate(cfg)[0]
    cfg.optim = OptimConfig(frozen=[["io", "fast"], ["slow", "slow"]], frozen_biases=["io"])
    assert validate(cfg) == []


def test_extra_data_folders_are_checked_before_training():
    """`data.extra` and the pipeline's `imitate_extra` name folders beside data.root; each
    missing one (or data.root itself) is named in the config's one message."""
    from apps.pipeline import PipelineConfig
    from apps.train import validate

    cfg = quick()
    cfg.data.extra = ["demos_nowhere", "demos", "demos_setdown"]
    cfg.pipeline = PipelineConfig(enabled=True, imitate_extra=["demos_gone"])
    problems = validate(cfg)
    assert [p.split(":")[0] for p in problems if "extra" in p] == [
        "data.extra[0] 'demos_nowhere'", "data.extra[1] 'demos' is data.root itself",
        "pipeline.imitate_extra[0] 'demos_gone'"]
    assert str(ROOT / "data" / "demos_nowhere") in problems[0]
    cfg.data.extra, cfg.pipeline.imitate_extra = ["demos_setdown"], ["demos_setdown"]
    assert validate(cfg) == []


@pytest.mark.parametrize("arg,needle", [("lopp.epochs=3", "lopp"),
                                        ("loop.epochs=many", "loop.epochs"),
                                        ("optim=adamw", "adam sgd"),
                                        ("model.n_fast=0", "n_fast must be in 1..4096"),
                                        ("model.is_layout=grid",
                                         "is_layout must be random or corners"),
                                        ("loop.shards=0", "loop.shards must be >= 1"),
                                        ("loop.open_ratio_final=2",
                                         "loop.open_ratio_final must be in [0, 1]"),
                                        ("optim.continue_lr=0",
                                         "optim.continue_lr must be in (0, 10]"),
                                        ("loop.input_noise_on=[P,Vv]",
                                         "loop.input_noise_on has ['Vv']"),
                                        ("data.extra=[demos_nowhere]",
                                         "data.extra[0] 'demos_nowhere': no demonstrations in")])
def test_cli_rejects_wrong_key_or_value(tmp_path, arg, needle):
    r = subprocess.run([sys.executable, str(ROOT / "train.py"), arg,
                        f"hydra.run.dir={tmp_path}/run"], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 2
    assert needle in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "run" / "checkpoint.json").exists()


def test_a_sequence_in_root_and_extra_fails_before_training(tmp_path):
    """data.extra naming a copy of data.root's sequences is refused in one message, before the
    run's folder is made."""
    data = tmp_path / "data"
    shutil.copytree(ROOT / "data" / "demos", data / "demos")
    shutil.copytree(ROOT / "data" / "demos", data / "demos_again")
    cfg = quick()
    cfg.data.root, cfg.data.extra = str(data / "demos"), ["demos_again"]
    with pytest.raises(DemoError, match="(?s)18 problems.*demos_again/.*repeats .*demos/.* of an "
                                        "earlier folder"):
        run(cfg, tmp_path / "x", log=lambda *_: None)
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("overrides,lr", [
    (["experiment=imitate_rl"], 0.0005),                        # Adam's gentle continuation
    (["optim=sgd", "experiment=imitate_rl"], 0.02),             # plain GD at its own rate
    (["experiment=imitate_rl", "optim=sgd"], 0.02),
    (["experiment=imitate_rl", "optim.lr=0.001"], 0.001),       # still the user's to set
    (["experiment=pipeline"], 0.003)])                          # the first training's
def test_the_imitation_continues_at_the_optimizers_rate(overrides, lr):
    """`experiment=imitate_rl` (and the pipeline's imitation stage, `apps.pipeline`) train at
    `optim.continue_lr`, which each optimizer's config sets: with `optim=sgd` the imitation no
    longer runs at Adam's rate."""
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore
    from omegaconf import OmegaConf

    from runio.overrides import CONF

    ConfigStore.instance().store(name="train_schema", node=TrainApp)
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        app = OmegaConf.to_object(compose("train", overrides=overrides))
    assert app.optim.lr == lr
    assert app.optim.continue_lr == (0.02 if "optim=sgd" in overrides else 0.0005)


def test_cli_run_writes_its_lines_to_train_log(tmp_path):
    """What train.py prints is also in <run dir>/train.log, each line with its time, and
    outputs/latest (under the working directory) points at the run."""
    r = subprocess.run([sys.executable, str(ROOT / "train.py"), "loop.epochs=2",
                        f"data.root={ROOT / 'data/demos'}", "eval.execute=false",
                        "eval.recognize=false", "eval.is_map_n=3", "hydra.run.dir=run"],
                       capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    log = (tmp_path / "run" / "train.log").read_text().splitlines()
    assert "trained 2 epochs" in r.stdout
    assert any(re.match(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d+ trained 2 epochs", ln) for ln in log)
    assert (tmp_path / "outputs" / "latest" / "summary.json").exists()
