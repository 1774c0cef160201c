"""Data-parallel training under torchrun (`mtrnn.distributed`): two ranks on the CPU train the
weights one process trains on the same data (bit for bit against the same two-part split on
the numba backend, within a stated float tolerance against the unsplit batch and on the torch
backend), rank 0 alone writes, resuming works, and a wrong start is one clear line."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from safetensors.torch import load_file

ROOT = Path(__file__).resolve().parent.parent
SHORT = ["loop.epochs=12", "eval.execute=false", "eval.recognize=false", "eval.is_map_n=2",
         "threads=1", f"data.root={ROOT / 'data' / 'demos'}"]
#: after 12 Adam epochs (lr 0.003) from the same start, float32: the gradients' sums differ
#: only in their order, ~1e-7 relative; the weights measured within 1.2e-6
ATOL = 1e-5


def launch(args, cwd, env, torchrun=False, timeout=300):
    pre = [sys.executable, "-m", "torch.distributed.run", "--standalone",
           "--nproc_per_node=2"] if torchrun else [sys.executable]
    return subprocess.run([*pre, str(ROOT / "train.py"), *args], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=timeout)


def weights(run: Path) -> dict[str, torch.Tensor]:
    meta = json.loads((run / "checkpoint.json").read_text())
    t = load_file(run / meta["safetensors"])
    return {k: v for k, v in t.items() if k.startswith("model.")}


@pytest.fixture
def env(tmp_path):
    e = dict(os.environ)
    e["TMPDIR"] = str(tmp_path / "tmp")        # where rank 1 keeps Hydra's scratch folder
    (tmp_path / "tmp").mkdir()
    return e


@pytest.mark.slow
def test_two_ranks_train_the_one_process_weights_and_rank0_alone_writes(tmp_path, env):
    runs = tmp_path / "runs"
    r = launch([*SHORT, "loop.distributed=true", f"hydra.run.dir={runs / 'ddp'}"], tmp_path,
               env, torchrun=True)
    assert r.returncode == 0, r.stderr[-3000:]
    for name, extra in (("shards2", ["loop.shards=2"]), ("whole", [])):
        r = launch([*SHORT, *extra, f"hydra.run.dir={runs / name}"], tmp_path, env)
        assert r.returncode == 0, r.stderr[-3000:]
    ddp, shards2, whole = (weights(runs / n) for n in ("ddp", "shards2", "whole"))
    assert all(torch.equal(ddp[k], shards2[k]) for k in ddp)
    assert all(torch.allclose(ddp[k], whole[k], rtol=0, atol=ATOL) for k in ddp)
    assert not all(torch.equal(ddp[k], whole[k]) for k in ddp)   # a real split, not one run
    s = json.loads((runs / "ddp" / "summary.json").read_text())
    assert s["distributed"] == {"ranks": 2, "backend": "gloo"} and s["epochs"] == 12
    # one run folder, one log: rank 1 wrote nothing that stays
    assert sorted(p.name for p in runs.iterdir()) == ["ddp", "shards2", "whole"]
    assert not list((tmp_path / "tmp").glob("hoap3-train-rank*"))
    log = (runs / "ddp" / "train.log").read_text()
    assert log.count("trained 12 epochs") == 1 and "data-parallel over 2 ranks" in log

    # resumed under torchrun to 20 epochs == 20 epochs straight
    r = launch([*SHORT, "loop.distributed=true", "loop.epochs=20", "resume=true",
                f"resume_dir={runs / 'ddp'}", f"hydra.run.dir={tmp_path / 'cmd'}"], tmp_path,
               env, torchrun=True)
    assert r.returncode == 0, r.stderr[-3000:]
    r = launch([*SHORT, "loop.distributed=true", "loop.epochs=20",
                f"hydra.run.dir={runs / 'straight'}"], tmp_path, env, torchrun=True)
    assert r.returncode == 0, r.stderr[-3000:]
    resumed, straight = weights(runs / "ddp"), weights(runs / "straight")
    assert all(torch.equal(resumed[k], straight[k]) for k in resumed)


@pytest.mark.slow
def test_two_ranks_on_the_torch_backend_agree_with_one_process(tmp_path, env):
    r = launch([*SHORT, "backend=torch", "loop.distributed=true",
                f"hydra.run.dir={tmp_path / 'ddp'}"], tmp_path, env, torchrun=True)
    assert r.returncode == 0, r.stderr[-3000:]
    r = launch([*SHORT, "backend=torch", f"hydra.run.dir={tmp_path / 'one'}"], tmp_path, env)
    assert r.returncode == 0, r.stderr[-3000:]
    a, b = weights(tmp_path / "ddp"), weights(tmp_path / "one")
    assert all(torch.allclose(a[k], b[k], rtol=0, atol=ATOL) for k in a)
    assert json.loads((tmp_path / "ddp" / "summary.json").read_text())["backend"] == "torch"


def test_a_wrong_start_is_one_clear_line(tmp_path, env):
    r = launch([*SHORT, "loop.distributed=true", f"hydra.run.dir={tmp_path / 'x'}"], tmp_path,
               env)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        "train.py: error: loop.distributed=true: RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR, "
        "MASTER_PORT not set; start it with torchrun, e.g. torchrun --standalone "
        "--nproc_per_node=2 train.py loop.distributed=true threads=1"]
    assert not (tmp_path / "x").exists()
    r = launch([*SHORT, "loop.distributed=true", "experiment=pipeline"], tmp_path,
               {**env, "RANK": "0", "WORLD_SIZE": "1", "LOCAL_RANK": "0",
                "MASTER_ADDR": "127.0.0.1", "MASTER_PORT": "29999"})
    assert r.returncode == 2
    assert "loop.distributed and pipeline.enabled exclude each other" in r.stderr
    r = launch([*SHORT, f"hydra.run.dir={tmp_path / 'y'}"], tmp_path,
               {**env, "RANK": "0", "WORLD_SIZE": "2"})
    assert r.returncode == 2
    assert "started as one of 2 processes (torchrun) but loop.distributed is false" in r.stderr
