"""Each class of bad input a user met (issue list: demo index entries, checkpoints, configs and
arguments, DNF YAML, runs that fail after Hydra starts) gets one clear line naming what is
wrong, exit status 2 from a command, no traceback, and nothing on disk changed or left behind.
`tests/test_fuzz.py` generalises these to every key."""

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml

from dnf.config import ArchitectureError, from_dict
from mtrnn.brain import Brain
from mtrnn.checkpoint import CheckpointError
from robots.demos import DemoError, load_demos

ROOT = Path(__file__).resolve().parent.parent
DEMOS = ROOT / "data" / "demos"
REGRESSION = ROOT / "tests" / "data" / "regression"


def tree(root: Path) -> dict[str, str]:
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            if p.is_file() else "dir" for p in sorted(root.rglob("*"))}


def command(args, cwd: Path, timeout=300):
    """Run an entry point; returns (exit status, stderr). The checks every bad input shares:
    exit 2, one line `prog: error: ...`, no traceback."""
    r = subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd,
                       timeout=timeout)
    return r.returncode, r.stderr


def no_run_left(root: Path) -> bool:
    """No run folder (nor any file) under `root`/outputs."""
    return not (root / "outputs").exists() or not any((root / "outputs").rglob("*"))


def one_clear_line(code, err, prog):
    assert code == 2, err
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{prog}: error:"), err
    assert "np." not in err, err
    return lines[0]


# -- demonstrations --------------------------------------------------------------------------
@pytest.fixture
def demos(tmp_path):
    root = tmp_path / "demos"
    shutil.copytree(DEMOS, root)
    return root


def edit_index(root: Path, edit) -> None:
    index = json.loads((root / "index.json").read_text())
    edit(index)
    (root / "index.json").write_text(json.dumps(index))


def entry(i, **kw):
    return lambda index: index["sequences"][i].update(kw)


@pytest.mark.parametrize("edit,needle", [
    (entry(0, file=7), "'file' must be a file name ending in .npz, got 7"),
    (entry(0, offset_cm="abc"), "'offset_cm' must be a number in [-6, 6], got 'abc'"),
    (entry(0, offset_cm=float("nan")), "'offset_cm' must be a number in [-6, 6], got nan"),
    (entry(0, outcome_ok="false"), "'outcome_ok' must be true or false, got 'false'"),
    (entry(0, steps="121"), "'steps' must be an integer in 2..200, got '121'"),
    (entry(0, file="../self_RK_offset-2cm.npz"), "points outside the data folder"),
    (entry(0, file="/etc/self_RK_offset-2cm.npz"), "points outside the data folder"),
    (lambda i: i.update(schema_version=True), "schema_version is True, this code reads 1"),
    (lambda i: i.update(sequences=[]), "'sequences' is empty"),
    (lambda i: i["sequences"].append(dict(i["sequences"][0])), "repeats the 'file'"),
])
def test_bad_index_entry_is_one_problem_naming_it(demos, edit, needle):
    edit_index(demos, edit)
    before = tree(demos)
    with pytest.raises(DemoError) as err:
        load_demos(demos)
    assert needle in str(err.value) and len(err.value.problems) == 1, str(err.value)
    assert "\n" not in str(err.value)
    assert tree(demos) == before


def test_zero_length_arrays_are_one_problem(demos):
    from robots.demos import npz_bytes

    name = "self_RK_offset+0cm.npz"
    with __import__("numpy").load(demos / name) as z:
        arrays = {k: z[k][:0] for k in z.files}
    (demos / name).write_bytes(npz_bytes(arrays))
    edit_index(demos, lambda i: [e.pop("sha256") for e in i["sequences"]])
    with pytest.raises(DemoError, match=r"self_RK_offset\+0cm.npz: 0 steps, expected 2..200"):
        load_demos(demos)


def test_train_on_an_empty_demo_index_stops_before_anything_is_written(demos, tmp_path):
    edit_index(demos, lambda i: i.update(sequences=[]))
    code, err = command([str(ROOT / "train.py"), f"data.root={demos}",
                         f"hydra.run.dir={tmp_path}/run"], cwd=tmp_path)
    line = one_clear_line(code, err, "train.py")
    assert "'sequences' is empty" in line
    assert not (tmp_path / "run").exists() and not (tmp_path / "outputs").exists()


def test_a_failure_after_hydra_starts_leaves_no_run_folder(demos, tmp_path):
    """The config is fine, the data is not (a damaged file): the run folder Hydra made is
    removed again, with its blank log."""
    name = "self_UK_offset+0cm.npz"
    (demos / name).write_bytes((demos / name).read_bytes()[:500])
    code, err = command([str(ROOT / "train.py"), f"data.root={demos}", "loop.epochs=2"],
                        cwd=tmp_path)                  # Hydra's own outputs/<date>/<time>_train
    line = one_clear_line(code, err, "train.py")
    assert name in line and "sha256" in line
    assert sorted(p.name for p in tmp_path.iterdir()) in (["demos"], ["demos", "outputs"])
    assert no_run_left(tmp_path)


# -- checkpoints -----------------------------------------------------------------------------
@pytest.fixture
def ckpt(tmp_path):
    d = tmp_path / "run"
    shutil.copytree(REGRESSION, d)
    return d


def edit_meta(d: Path, edit) -> None:
    meta = json.loads((d / "checkpoint.json").read_text())
    edit(meta)
    (d / "checkpoint.json").write_text(json.dumps(meta))


def edit_tensors(d: Path, edit) -> None:
    from safetensors.torch import load, save

    meta = json.loads((d / "checkpoint.json").read_text())
    t = load((d / meta["safetensors"]).read_bytes())
    edit(t)
    data = save(t)
    (d / meta["safetensors"]).write_bytes(data)
    edit_meta(d, lambda m: m.update(sha256=hashlib.sha256(data).hexdigest()))


@pytest.mark.parametrize("edit,needle", [
    (lambda d: edit_meta(d, lambda m: m.pop("sha256")), "'sha256' must be 64 hex digits"),
    (lambda d: edit_meta(d, lambda m: m.pop("safetensors")), "'safetensors' must name"),
    (lambda d: edit_meta(d, lambda m: m.pop("lengths")), "missing key 'lengths'"),
    (lambda d: edit_meta(d, lambda m: m.update(dtype="float99")),
     "'dtype' must be float32 or float64, got 'float99'"),
    (lambda d: edit_tensors(d, lambda t: t.pop("x0")), "tensor x0 missing"),
    (lambda d: edit_tensors(d, lambda t: t.update({"tpm.Vd.ref": t["tpm.Vd.ref"][:-1]})),
     "tensor tpm.Vd.ref has shape (35, 2)"),
    (lambda d: edit_tensors(d, lambda t: t["model.W_cc"].__setitem__((0, 0), float("nan"))),
     "tensors with NaN/inf: model.W_cc"),
])
def test_bad_checkpoint_is_one_clear_error(ckpt, edit, needle):
    edit(ckpt)
    before = tree(ckpt)
    with pytest.raises(CheckpointError) as err:
        Brain.load(ckpt / "checkpoint")
    assert needle in str(err.value) and "\n" not in str(err.value), str(err.value)
    assert str(ckpt) in str(err.value)
    assert tree(ckpt) == before


def test_plan_on_nan_weights_exits_2_and_leaves_no_run_folder(ckpt, tmp_path):
    edit_tensors(ckpt, lambda t: t["model.W_out"].__setitem__((1, 2), float("nan")))
    code, err = command([str(ROOT / "plan.py"), f"checkpoint={ckpt}",
                         "hydra.run.dir=outputs/plan"], cwd=tmp_path)
    line = one_clear_line(code, err, "plan.py")
    assert "NaN/inf: model.W_out" in line
    assert no_run_left(tmp_path)


def test_resume_on_a_checkpoint_without_history_writes_nothing(ckpt, tmp_path):
    from apps.train import DataConfig, TrainApp, run

    before = tree(ckpt)
    cfg = TrainApp(resume=True, resume_dir=str(ckpt), data=DataConfig(root=str(DEMOS)))
    with pytest.raises(CheckpointError, match="cannot resume: no training 'history'"):
        run(cfg, tmp_path / "x", log=lambda *_: None)
    assert tree(ckpt) == before and not (tmp_path / "x").exists()


# -- configs and arguments --------------------------------------------------------------------
@pytest.mark.parametrize("args,needle", [
    (["train.py", "loop.checkpoint_every=0"], "loop.checkpoint_every must be >= 1, got 0"),
    (["train.py", "loop.log_every=0"], "loop.log_every must be >= 1, got 0"),
    (["train.py", "-m", "model.seed=0,1", "lopp.epochs=3"], "lopp"),
    (["train.py", "--multirun", f"data.root={DEMOS}", "optim.lr=0.01,nan"],
     "optim.lr=nan]: optim.lr must be a finite number, got nan"),
    (["plan.py", f"checkpoint={REGRESSION}", "planner.min_step=500"],
     "planner.min_step 500 must be below the imagery's 141 steps"),
    (["plan.py", f"checkpoint={REGRESSION}", "planner.steps=-5"], "planner.steps must be >= 0"),
    (["plan.py", f"checkpoint={REGRESSION}", "iis.n=0"], "iis.n must be in 2..51"),
    (["plan.py", "goal=upside_down"], "unknown goal 'upside_down'"),
    (["train.py", f"data.root={DEMOS}", "backend=jax"],
     "backend must be one of auto, torch, numba, got 'jax'"),
    (["train.py", f"data.root={DEMOS}", "device=tpu9"], "device 'tpu9' is not a torch device"),
    (["train.py", f"data.root={DEMOS}", "backend=torch", "loop.shards=2"],
     "the torch backend runs it whole (loop.shards=1)"),
    (["plan.py", f"checkpoint={REGRESSION}", "backend=numba", "device=cuda"],
     "no CUDA device on this machine" if not __import__("torch").cuda.is_available()
     else "numba runs on the CPU only"),
    (["joint.py", "scenario.end_s=1e7"], "steps, more than 200000"),
    (["joint.py", "dt_s=1e-9"], "steps, more than 200000"),
])
def test_bad_config_is_one_line_before_hydra_starts(tmp_path, args, needle):
    code, err = command([str(ROOT / args[0]), *args[1:], "hydra.run.dir=run",
                         "hydra.sweep.dir=multirun"], cwd=tmp_path, timeout=120)
    line = one_clear_line(code, err, args[0])
    assert needle in line, line
    assert list(tmp_path.iterdir()) == []        # no run folder, no multirun folder


# -- DNF YAML ---------------------------------------------------------------------------------
FIELD = {"name": "A", "size": 20, "populations": ["x", "y"]}


@pytest.mark.parametrize("change,needle", [
    ({"tau": "ten"}, "fields[0].tau must be a finite number, got 'ten'"),
    ({"size": 10.5}, "fields[0].size must be an integer, got 10.5"),
    ({"size": 10**7}, "more than 1 GiB (largest: field A of size 10000000)"),
    ({"h": float("nan")}, "fields[0].h must be a finite number, got nan"),
    ({"populations": "AU5"}, "fields[0].populations must be a list, got 'AU5'"),
    ({"kernel": {"sigma": 0}}, "kernel.sigma must be > 0"),
])
def test_bad_dnf_field_is_one_clear_error(change, needle):
    with pytest.raises(ArchitectureError) as err:
        from_dict({"fields": [FIELD | change]}, "t")
    assert needle in str(err.value), str(err.value)


@pytest.mark.parametrize("conn,needle", [
    ({"source": "A.x", "target": "A.y", "weight": "heavy"},
     "connections[0].weight must be a finite number, got 'heavy'"),
    ({"source": [], "target": "A.y"}, "connections[0].source is an empty list"),
    ({"source": "A.z", "target": "A.y"}, "unknown population 'z'"),
])
def test_bad_dnf_connection_is_one_clear_error(conn, needle):
    with pytest.raises(ArchitectureError, match=None) as err:
        from_dict({"fields": [FIELD], "connections": [conn]}, "t")
    assert needle in str(err.value), str(err.value)


def test_dnf_yaml_file_error_names_the_file(tmp_path):
    from dnf.config import load

    p = tmp_path / "a.yaml"
    p.write_text(yaml.safe_dump({"fields": [FIELD | {"size": "big"}]}))
    with pytest.raises(ArchitectureError, match=r"a\.yaml: .*fields\[0\]\.size"):
        load(p)


def test_nan_weights_never_reach_a_plan(ckpt):
    """The planner's own guard: a search that turns non-finite is an error, not 'distance
    nan, label RK' (here a goal state with a NaN in it)."""
    from mtrnn.planner import PlannerConfig, goal_of, search
    from robots.goal import GoalConfig, goal_observation

    brain = Brain.load(ckpt / "checkpoint")[0]
    goal = goal_of(goal_observation(GoalConfig()), brain)
    goal["Vd"][0] = float("nan")
    with pytest.raises(ValueError, match="non-finite"):
        search(brain, goal, PlannerConfig(starts=2, iterations=3))
    assert torch.isfinite(brain.model.W_cc).all()


@pytest.mark.parametrize("module,argv,needle", [
    ("mtrnn.recognize", ["--checkpoint", "/nonexistent"], "no checkpoint there"),
    ("mtrnn.recognize", ["--checkpoint", str(REGRESSION), "--demos", "/nonexistent"],
     "index.json: missing"),
    ("apps.report", ["--outputs", "/nonexistent"], "no such folder"),
    ("mtrnn.workspace", ["--checkpoint", "/nonexistent"], "no such folder"),
    ("mtrnn.workspace", ["--checkpoint", str(ROOT / "conf")], "neither a run"),
    ("mtrnn.workspace", ["--checkpoint", str(REGRESSION), "--json", "/nonexistent/w.json"],
     "is not a folder"),
    ("mtrnn.execute", ["--checkpoint", str(REGRESSION), "--is", "0.5", "0.5"],
     "--is and --as go together"),
    ("mtrnn.execute", ["--checkpoint", str(REGRESSION), "--is", "1.5", "0.5", "--as", "RL"],
     "must be in [0, 1], got '1.5'"),
    ("mtrnn.execute", ["--checkpoint", str(REGRESSION), "--region", "RX"], "invalid choice"),
    ("joint.report", ["--pictures", "/nonexistent"], "no such folder"),
    ("robots.record", ["--out", str(ROOT / "README.md")], "exists and is not a folder"),
    ("robots.pictures", ["--demos", "/nonexistent"], "no such folder"),
])
def test_other_commands_bad_arguments(module, argv, needle, capsys, tmp_path, monkeypatch):
    import importlib

    monkeypatch.chdir(tmp_path)
    main = importlib.import_module(module).main
    with pytest.raises(SystemExit) as e:
        main(argv)
    err = capsys.readouterr().err
    line = one_clear_line(e.value.code, err, f"python -m {module}")
    assert needle in line, line
    assert list(tmp_path.iterdir()) == []
