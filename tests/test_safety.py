"""Nothing lost: a kill at any point of writing a checkpoint or a recording leaves a loadable
previous (or the new) state; the recorder never replaces a folder of other files; training that
diverges keeps its last good checkpoint and `outputs/latest` where it was."""

import json
import os
import signal
import stat
import subprocess
import sys
from pathlib import Path

import pytest
import torch

import runio.atomic
from mtrnn.brain import Brain
from mtrnn.checkpoint import CheckpointError
from robots.demos import RecordError, load_demos, replaceable_problems, write_demos
from runio.atomic import recover_folder

ROOT = Path(__file__).resolve().parent.parent
DEMOS = ROOT / "data" / "demos"
REGRESSION = ROOT / "tests" / "data" / "regression" / "checkpoint"


#: The child: traps every file-system step and SIGKILLs itself just before the k-th.
CHILD = """
import os, pathlib, shutil, signal, sys
import runio.atomic
_kill_at, _exchange = int(sys.argv[1]), sys.argv[2] == "1"
_calls = [0]
def trap(orig):
    def f(*a, **kw):
        _calls[0] += 1
        if _calls[0] == _kill_at:
            os.kill(os.getpid(), signal.SIGKILL)
        return orig(*a, **kw)
    return f
for mod, name in [(os, "fsync"), (os, "rename"), (os, "replace"), (os, "unlink"),
                  (os, "rmdir"), (shutil, "rmtree"),
                  (pathlib.Path, "write_bytes"), (pathlib.Path, "write_text")]:
    setattr(mod, name, trap(getattr(mod, name)))
runio.atomic.exchange = trap(runio.atomic.exchange if _exchange else lambda a, b: False)
"""


def killed_at(k: int, code: str, atomic_exchange: bool = True) -> bool:
    """Run `code` in a child process that SIGKILLs itself just before its k-th file-system step
    (a file written, an fsync, a rename, an exchange, an unlink, a directory removed). True if
    the child was killed there, False if `code` finished first (k is past the last step)."""
    r = subprocess.run([sys.executable, "-c", CHILD + code, str(k), str(int(atomic_exchange))],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    if r.returncode == -signal.SIGKILL:
        return True
    assert r.returncode == 0, r.stderr
    return False


def every_kill_point(code: str, check, atomic_exchange: bool = True) -> int:
    """Kill `code` at each of its steps in turn, `check()` after each; returns the steps."""
    k = 1
    while killed_at(k, code, atomic_exchange):
        check()
        k += 1
    check()
    return k - 1


# -- checkpoints -------------------------------------------------------------------------------
def test_a_kill_while_saving_a_checkpoint_leaves_a_whole_one(tmp_path):
    brain, _, _ = Brain.load(REGRESSION)
    path = tmp_path / "run" / "checkpoint"
    brain.save(path, extra_meta={"epoch": 1})
    v1 = {k: v.clone() for k, v in brain.model.named_parameters()}
    with torch.no_grad():
        brain.model.W_cc.add_(1.0)
    v2 = {k: v.clone() for k, v in brain.model.named_parameters()}

    def check():
        b, _, meta = Brain.load(path)          # never raises: a whole checkpoint is there
        want = v1 if meta["epoch"] == 1 else v2
        for k, p in b.model.named_parameters():
            assert torch.equal(p, want[k]), (meta["epoch"], k)
        names = sorted(p.name for p in path.parent.iterdir())
        assert sum(n.endswith(".safetensors") for n in names) <= 2, names

    torch.save(v2, tmp_path / "v2.pt")
    steps = every_kill_point(f"""
import torch
from mtrnn.brain import Brain
brain = Brain.load({str(REGRESSION)!r})[0]
with torch.no_grad():
    for k, p in brain.model.named_parameters():
        p.copy_(torch.load({str(tmp_path / "v2.pt")!r})[k])
brain.save({str(path)!r}, extra_meta={{"epoch": 2}})
""", check)
    assert steps >= 6          # writes, fsyncs, renames and the old tensors' removal
    assert Brain.load(path)[2]["epoch"] == 2
    brain.save(path, extra_meta={"epoch": 3})     # and the next save tidies what kills left
    assert {p.name for p in path.parent.iterdir()} == {
        "checkpoint.json", json.loads((path.parent / "checkpoint.json").read_text())[
            "safetensors"]}


def test_nan_weights_are_neither_saved_nor_loaded(tmp_path):
    brain, _, _ = Brain.load(REGRESSION)
    path = tmp_path / "checkpoint"
    brain.save(path, extra_meta={"epoch": 1})
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    with torch.no_grad():
        brain.model.W_cc[0, 0] = float("nan")
    with pytest.raises(CheckpointError, match="NaN/inf: model.W_cc.*previous checkpoint is kept"):
        brain.save(path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


# -- recordings ----------------------------------------------------------------------------------
def two_recordings(tmp_path):
    """The shipped recording as v1, and a v2 with two of its sequences, both whole."""
    index = json.loads((DEMOS / "index.json").read_text())
    files = {e["file"]: (DEMOS / e["file"]).read_bytes() for e in index["sequences"]}
    v2 = dict(index, sequences=index["sequences"][:2], note="v2")
    return (index, files), (v2, {e["file"]: files[e["file"]] for e in v2["sequences"]})


@pytest.mark.parametrize("atomic_exchange", [True, False], ids=["exchange", "two-renames"])
def test_a_kill_while_recording_leaves_a_loadable_folder(tmp_path, atomic_exchange):
    (i1, f1), (i2, f2) = two_recordings(tmp_path)
    out = tmp_path / "demos"
    write_demos(out, i1, f1)

    def check():
        recover_folder(out)     # what the next recording does first (no-op with exchange)
        n = len(load_demos(out))
        assert n in (24, 2)
        assert sorted(p.name for p in out.iterdir()) == sorted(
            ["index.json"] + list(f1 if n == 24 else f2))

    (tmp_path / "v2.json").write_text(json.dumps(i2))
    steps = every_kill_point(f"""
import json
from pathlib import Path
from robots.demos import write_demos
index = json.loads(Path({str(tmp_path / "v2.json")!r}).read_text())
files = {{e["file"]: Path({str(DEMOS)!r}, e["file"]).read_bytes() for e in index["sequences"]}}
write_demos({str(out)!r}, index, files)
""", check, atomic_exchange)
    assert steps >= 5
    write_demos(out, i1, f1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demos", "v2.json"]   # no leftovers


def test_with_an_exchange_the_folder_is_never_missing(tmp_path):
    """Linux and macOS swap the folders in one step: a reader never finds no folder."""
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    (a / "x").write_text("a")
    if not runio.atomic.exchange(a, b):
        pytest.skip("no atomic exchange on this system (the two-renames path is tested)")
    assert (b / "x").read_text() == "a" and not (a / "x").exists()


def test_recorder_refuses_a_folder_of_other_files(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("years of work")
    with pytest.raises(RecordError, match="thesis.tex.*not replaced"):
        write_demos(out, {"sequences": []}, {})
    assert (out / "thesis.tex").read_text() == "years of work"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]
    (i1, f1), _ = two_recordings(tmp_path)
    rec = tmp_path / "rec"
    write_demos(rec, i1, f1)
    assert replaceable_problems(rec) == []          # a previous recording may be replaced
    (rec / "notes.txt").write_text("mine")
    assert "notes.txt" in replaceable_problems(rec)[0]


def test_recorder_cli_on_a_folder_of_other_files_exits_2_and_keeps_them(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "a.txt").write_text("keep")
    r = subprocess.run([sys.executable, "-m", "robots.record", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 2
    assert r.stderr.startswith("python -m robots.record: error:") and "a.txt" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert [p.name for p in out.iterdir()] == ["a.txt"] and (out / "a.txt").read_text() == "keep"


def test_a_new_recording_folder_has_the_usual_permissions(tmp_path):
    (i1, f1), _ = two_recordings(tmp_path)
    out = tmp_path / "demos"
    write_demos(out, i1, f1)
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o777 & ~umask


# -- training ------------------------------------------------------------------------------------
def test_divergence_keeps_the_last_good_checkpoint_and_latest(tmp_path):
    from dataclasses import replace

    from apps.train import DataConfig, EvalConfig, TrainApp, run
    from mtrnn.trainer import LoopConfig, OptimConfig, TrainingDiverged

    outputs = tmp_path / "outputs"
    quiet = {"log": lambda *_: None}
    cfg = TrainApp(data=DataConfig(root=str(DEMOS)),
                   eval=EvalConfig(is_map_n=3, execute=False, recognize=False),
                   loop=LoopConfig(epochs=6, checkpoint_every=1))
    good = tmp_path / "good"
    run(cfg, good, outputs=outputs, **quiet)
    first, _, meta = Brain.load(good / "checkpoint")
    assert meta["epoch"] == 5
    # resumed at Adam lr 1 without a clip, the first step throws the loss up: with a
    # checkpoint due every epoch, the stepped (diverged) weights must not reach the disk
    bad = replace(cfg, resume=True, resume_dir=str(good),
                  optim=OptimConfig(lr=1.0, clip=0.0, diverge_factor=1.5),
                  loop=LoopConfig(epochs=20, checkpoint_every=1))
    with pytest.raises(TrainingDiverged, match=r"epoch 7: .*diverged.*last good checkpoint, "
                                               r"epoch 5, is kept"):
        run(bad, tmp_path / "ignored", outputs=outputs, **quiet)
    brain, _, meta = Brain.load(good / "checkpoint")     # loads: finite, whole, the epoch-5 one
    assert meta["epoch"] == 5 and len(meta["history"]["loss"]) == 6
    for (n, p), (_, q) in zip(brain.model.named_parameters(), first.model.named_parameters(),
                              strict=True):
        assert torch.equal(p, q), n
    assert (outputs / "latest").resolve() == good.resolve()


def test_nan_learning_rate_is_refused_before_anything_is_written(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "train.py"), "optim.lr=nan",
                        f"hydra.run.dir={tmp_path}/run"], capture_output=True, text=True,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip() == "train.py: error: optim.lr must be a finite number, got nan"
    assert list(tmp_path.iterdir()) == []
