"""Corrective training (mtrnn.corrective): the robot acts out its taught sequences, and the
readings it acted on become the training input while the teacher's codes stay the targets; a
run with it says so in its summary and checkpoint, and the imitation never runs it."""

from dataclasses import replace
from pathlib import Path

import pytest
import torch

from apps.train import DataConfig, EvalConfig, TrainApp, resume_problems, run, validate
from mtrnn.brain import Brain
from mtrnn.checkpoint import load as load_ckpt
from mtrnn.corrective import CorrectiveConfig, act_taught, corrective_batch, tally
from mtrnn.data import encode, make_batch
from mtrnn.trainer import LoopConfig
from robots.demos import load_folders

ROOT = Path(__file__).resolve().parent.parent
REGRESSION = ROOT / "tests" / "data" / "regression"


def test_the_runs_readings_become_the_input_and_the_teachers_codes_stay_the_targets(brain):
    demos = [d for d in load_folders([ROOT / "data/demos"], actions=("UL",),
                                     modes=("self", "other"))
             if d.mode == "other" or d.offset_cm in (-2.0, 2.0)]
    batch = make_batch(demos, brain.maps, brain.actions)
    cfg = CorrectiveConfig(rounds=1, trials=2, clean=1)
    runs = act_taught(brain, demos, cfg, 0)
    own = [i for i, d in enumerate(demos) if d.mode == "self"]
    assert [(r["row"], r["trial"]) for r in runs] == [(i, k) for i in own for k in (0, 1)]
    assert tally(demos, runs) == {"UL": [sum(r["label"] == "UL" for r in runs), 4]}
    out = corrective_batch(batch, demos, brain, runs, cfg.trials, cfg.clean)
    assert out.inputs.shape == (3, *batch.q.shape)
    assert torch.equal(out.q, batch.q) and torch.equal(out.mask, batch.mask)
    for r in runs:
        i, k, ex = r["row"], r["trial"], r["run"]
        n = demos[i].steps
        assert ex.P.shape[0] >= n                      # as long as the action's longest
        # the noisy readings the network acted on, not the teacher's
        want = encode(brain.maps, ex.P[:n], ex.Vd[:n], ex.Vv[:n])
        assert torch.allclose(out.inputs[k, i, :n], want)
        assert not torch.allclose(out.inputs[k, i, :n], batch.q[i, :n], atol=1e-3)
        assert not out.inputs[k, i, n:].any()          # padding stays padding
    # the two trials differ (noise seeds of their own), the clean variant is the teacher's
    assert not torch.equal(out.inputs[0, own[0]], out.inputs[1, own[0]])
    assert torch.equal(out.inputs[2], batch.q)
    for i, d in enumerate(demos):
        if d.mode == "other":
            assert all(torch.equal(out.inputs[k, i], batch.q[i]) for k in range(3))
    with pytest.raises(ValueError, match="not the batch's"):
        corrective_batch(batch, demos[::-1], brain, runs, cfg.trials, cfg.clean)


def test_a_first_training_with_corrective_rounds_reports_them(tmp_path):
    """The rounds act every taught self-mode sequence, train on, and the checkpoint is the
    corrected model (it differs from the one the epochs left), which resume refuses."""
    cfg = TrainApp(data=DataConfig(root=str(ROOT / "data/demos"), actions=["UL"],
                                   modes=["self"]),
                   loop=LoopConfig(epochs=4, checkpoint_every=4, log_every=2),
                   eval=EvalConfig(is_map_n=3, execute=False, recognize=False),
                   corrective=CorrectiveConfig(rounds=2, trials=1, clean=1, epochs=3))
    summary = run(cfg, tmp_path / "run", log=lambda *_: None)
    rounds = summary["corrective"]["rounds"]
    assert [r["round"] for r in rounds] == [0, 1]
    assert all(r["runs"] == {"UL": 3} for r in rounds)          # 3 taught ULs, 1 trial each
    tensors, meta = load_ckpt(tmp_path / "run" / "checkpoint")
    assert meta["corrective"] == {"rounds": 2}
    plain = run(replace(cfg, corrective=CorrectiveConfig()), tmp_path / "plain",
                log=lambda *_: None)
    assert plain["corrective"] is None
    other, _ = load_ckpt(tmp_path / "plain" / "checkpoint")
    assert any(not torch.equal(tensors[k], other[k]) for k in tensors if k.startswith("model."))
    brain_ = Brain.load(tmp_path / "run" / "checkpoint")[0]
    assert any("corrected after its training" in p
               for p in resume_problems(meta, cfg, brain_, []))


def test_corrective_settings_are_checked():
    bad = CorrectiveConfig(rounds=-1, trials=0, clean=-1, epochs=0, seed=0)
    problems = bad.validate()
    for needle in ("corrective.rounds must be in 0..100", "corrective.trials must be in 1..64",
                   "corrective.clean must be in 0..64", "corrective.epochs must be >= 1",
                   "corrective.seed must be >= 1 (seed 0 is the evaluation's"):
        assert any(needle in p for p in problems), (needle, problems)
    cfg = TrainApp(data=DataConfig(root=str(ROOT / "data/demos")), init_from=str(REGRESSION),
                   corrective=CorrectiveConfig(rounds=1))
    assert any("corrective.rounds > 0 and init_from" in p for p in validate(cfg))


def test_the_pipelines_imitation_stage_does_not_correct_again(tmp_path):
    """`experiment=pipeline corrective.rounds=2` corrects the first training only: the
    imitation stage it hands on has no rounds, so its init_from is not refused."""
    from apps.pipeline import PipelineConfig, continue_pipeline

    cfg = TrainApp(data=DataConfig(root=str(ROOT / "data/demos")),
                   corrective=CorrectiveConfig(rounds=2),
                   pipeline=PipelineConfig(enabled=True, goal=""))
    assert not [p for p in validate(cfg) if "corrective" in p]
    stages = []

    def stage(icfg, run_dir, log):
        stages.append(icfg)
        return {"mse": 0.0, "wall_s": 0.0, "is_map": {"share": {}}}

    first = {"mse": 0.0, "wall_s": 0.0, "is_map": {"share": {}}}
    (tmp_path / "checkpoint.json").write_text("{}")     # init_from's check: a checkpoint there
    continue_pipeline(cfg, tmp_path, first, stage, log=lambda *_: None)
    (icfg,) = stages
    assert icfg.init_from == str(tmp_path) and icfg.corrective.rounds == 0
    assert icfg.corrective.trials == cfg.corrective.trials
    assert not [p for p in validate(icfg) if "corrective" in p]
