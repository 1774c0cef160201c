"""Fuzz: malformed demonstrations, checkpoints, configs and YAML files built from the valid ones.

Every key of each valid input is mutated in turn: removed, given another type (a string, a
number, a bool, null, a list, a mapping), NaN, infinity, and values out of range (-1, 0, 1e12).
Each mutated input goes to the loader or the command-line check a user's input goes to, and the
outcome must be one of:

- refused with the loader's own error class, in one line that names the key (or the file), or,
  for a command line, `prog: error: ...` on stderr, exit status 2, no traceback;
- accepted, where the mutation leaves a valid input (another number in range, an optional key
  removed, a free-text string changed). A type change, NaN or infinity is never accepted.

Nothing on disk may change. The counts are printed (`pytest tests/test_fuzz.py -s`) and are in
the README's reliability table.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from dnf.config import ArchitectureError
from dnf.config import load as load_architecture
from mtrnn.brain import Brain
from mtrnn.checkpoint import CheckpointError
from robots.demos import DemoError, load_demos, npz_bytes

ROOT = Path(__file__).resolve().parent.parent
DEMOS = ROOT / "data" / "demos"
REGRESSION = ROOT / "tests" / "data" / "regression"
COUNTS: dict[str, dict[str, int]] = {}

TYPE_CHANGES = ("abc", 7, 1.5, True, None, [], {})
NONFINITE = (math.nan, math.inf)
RANGE = (-1, 0, 10**12)


def snapshot(root: Path) -> dict[str, str]:
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def kind(v) -> str:
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int | float):
        return "int" if isinstance(v, int) else "float"
    return type(v).__name__


DELETE = object()


def mutations(value):
    """(label, new value or DELETE, must_refuse) for one leaf."""
    out = [("removed", DELETE, None)]
    for t in TYPE_CHANGES:
        same = kind(t) == kind(value) or {kind(t), kind(value)} == {"int", "float"} and \
            kind(value) == "float"
        if not same:
            out.append((f"-> {t!r}", t, True))
    if isinstance(value, int | float) and not isinstance(value, bool):
        out += [(f"-> {v!r}", v, True) for v in NONFINITE]
        out += [(f"-> {v!r}", v, None) for v in RANGE if v != value]
    if isinstance(value, str):
        out.append(("-> ''", "", None))
    return out


def paths(doc, prefix=(), lists_first_only=True):
    """Every key path of a JSON-like document (lists: their first item stands for all)."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield (*prefix, k)
            yield from paths(v, (*prefix, k))
    elif isinstance(doc, list) and doc:
        for i, v in enumerate(doc[:1] if lists_first_only else doc):
            yield (*prefix, i)
            yield from paths(v, (*prefix, i))


def get(doc, path):
    for k in path:
        doc = doc[k]
    return doc


def mutated(doc, path, value):
    doc = copy.deepcopy(doc)
    parent = get(doc, path[:-1])
    if value is DELETE:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return doc


#: words a message may use for a key it is about (a removed field or population is reported
#: where it is missed: "unknown field 'X'", "unknown population 'y'")
ALIASES = {"fields": "field", "populations": "population", "connections": "connection"}


def key_named(msg: str, path) -> bool:
    names = [str(k) for k in path if isinstance(k, str)]
    return not names or any(n in msg or ALIASES.get(n, n) in msg for n in names[-2:])


def fuzz(name, doc, load, error, optional=(), free=(), skip=()):
    """Run every mutation of `doc` through `load(doc)`; returns the outcomes' counts."""
    counts = {"cases": 0, "refused": 0, "accepted": 0}
    bad = []
    for path in paths(doc):
        dotted = ".".join(map(str, path))
        if any(dotted == s or dotted.startswith(s + ".") for s in skip):
            continue
        for label, value, must_refuse in mutations(get(doc, path)):
            if value is DELETE:
                must_refuse = not (isinstance(path[-1], int) or
                                   any(dotted == o or dotted.startswith(o + ".")
                                       for o in optional))
            if must_refuse and value is not DELETE and any(
                    dotted == f or dotted.startswith(f + ".") for f in free):
                must_refuse = None       # free text / free-form values
            counts["cases"] += 1
            try:
                load(mutated(doc, path, value))
            except error as e:
                msg = str(e)
                counts["refused"] += 1
                if "\n" in msg and not msg.split("\n")[0].startswith("2 problems"):
                    bad.append(f"{dotted} {label}: not one line: {msg!r}")
                elif "np." in msg:
                    bad.append(f"{dotted} {label}: numpy's repr in the message: {msg!r}")
                elif not key_named(msg, path):
                    bad.append(f"{dotted} {label}: message does not name the key: {msg!r}")
                continue
            except Exception as e:  # noqa: BLE001 - the point: anything else is a failure
                bad.append(f"{dotted} {label}: {type(e).__name__}: {e}")
                continue
            counts["accepted"] += 1
            if os.environ.get("FUZZ_SHOW_ACCEPTED"):
                print(f"  accepted: {dotted} {label}")
            if must_refuse:
                bad.append(f"{dotted} {label}: accepted")
    COUNTS[name] = counts
    print(f"\n{name}: {counts}")
    assert not bad, f"{len(bad)} of {counts['cases']}:\n" + "\n".join(bad[:40])
    return counts


# -- demonstrations ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def demo_copy(tmp_path_factory):
    root = tmp_path_factory.mktemp("demos") / "demos"
    shutil.copytree(DEMOS, root)
    return root


def test_fuzz_demo_index(demo_copy):
    index = json.loads((demo_copy / "index.json").read_text())
    before = snapshot(demo_copy)

    def load(doc):
        path = demo_copy / "index.json"
        path.write_text(json.dumps(doc))
        try:
            load_demos(demo_copy)
        finally:
            path.write_text(json.dumps(index, indent=1) + "\n")

    # mjcf_sha256, arrays: descriptive; outcome: the recorder's label, for reading only
    fuzz("demo index.json", index, load, DemoError,
         optional=("mjcf_sha256", "arrays", "nq", "control_hz", "sequences.0.outcome",
                   "sequences.0.sha256"),
         free=("sequences.0.outcome",))
    (demo_copy / "index.json").write_text(json.dumps(index, indent=1) + "\n")
    assert snapshot(demo_copy) == before


def test_fuzz_demo_arrays(demo_copy):
    index = json.loads((demo_copy / "index.json").read_text())
    name = index["sequences"][0]["file"]
    with np.load(demo_copy / name, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    cases = refused = 0
    for key, a in arrays.items():
        text = a.dtype.kind == "U"
        nan = a.copy()
        if text:
            nan[3] = "Z"                       # an unknown primitive label
        else:
            nan.reshape(-1)[3] = np.nan
        for label, new in [("removed", None),
                           ("int dtype", np.zeros(a.shape, np.int64)),
                           ("a column less", a[:, :-1] if a.ndim == 2 else a[:, None]),
                           ("empty", a[:0]), ("one step", a[:1]), ("3-D", a[..., None]),
                           ("a step less", a[:-1]), ("NaN or bad label", nan)]:
            cases += 1
            bad = dict(arrays)
            if new is None:
                del bad[key]
            else:
                bad[key] = new
            data = npz_bytes(bad)
            doc = copy.deepcopy(index)
            doc["sequences"][0]["sha256"] = hashlib.sha256(data).hexdigest()
            root = demo_copy.parent / "mut"
            shutil.rmtree(root, ignore_errors=True)
            shutil.copytree(demo_copy, root)
            (root / name).write_bytes(data)
            (root / "index.json").write_text(json.dumps(doc))
            with pytest.raises(DemoError) as err:
                load_demos(root)
            refused += 1
            assert name in str(err.value), (key, label, str(err.value))
    COUNTS["demo arrays"] = {"cases": cases, "refused": refused, "accepted": 0}
    print(f"\ndemo arrays: {COUNTS['demo arrays']}")


# -- checkpoints ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ckpt_copy(tmp_path_factory):
    d = tmp_path_factory.mktemp("ckpt")
    shutil.copytree(REGRESSION, d / "run")
    return d / "run"


@pytest.mark.slow
def test_fuzz_checkpoint_json(ckpt_copy):
    meta = json.loads((ckpt_copy / "checkpoint.json").read_text())
    before = snapshot(ckpt_copy)

    def load(doc):
        path = ckpt_copy / "checkpoint.json"
        path.write_text(json.dumps(doc))
        try:
            Brain.load(ckpt_copy / "checkpoint")
        finally:
            path.write_text(json.dumps(meta, indent=1) + "\n")

    fuzz("checkpoint .json", meta, load, CheckpointError,
         optional=("epoch", "made_by", "dtype", "tpm.P.radius_start", "tpm.Vd.radius_start",
                   "tpm.Vv.radius_start", "classifier.cfg", "mtrnn", "tpm.P", "tpm.Vd",
                   "tpm.Vv", "lengths"),
         free=("epoch", "made_by", "mtrnn.tau_io", "mtrnn.tau_fast", "mtrnn.tau_slow",
               "mtrnn.mode_potential", "mtrnn.is_self_weight", "tpm.P.radius_start",
               "tpm.Vd.radius_start", "tpm.Vv.radius_start"),
         skip=("lengths.RK",))
    (ckpt_copy / "checkpoint.json").write_text(json.dumps(meta, indent=1) + "\n")
    assert snapshot(ckpt_copy) == before


def test_fuzz_checkpoint_tensors(ckpt_copy):
    from safetensors.torch import load, save

    meta = json.loads((ckpt_copy / "checkpoint.json").read_text())
    tensors = load((ckpt_copy / meta["safetensors"]).read_bytes())
    cases = 0
    root = ckpt_copy.parent / "mut"
    for key, t in tensors.items():
        for _, new in [("removed", None), ("a row less", t[:-1]),
                           ("another shape", t.reshape(-1)[:-1] if t.numel() > 1 else t[:0]),
                           ("NaN", t.clone().index_fill_(0, torch.tensor([0]), float("nan"))),
                           ("int", t.to(torch.int64))]:
            cases += 1
            bad = dict(tensors)
            if new is None:
                del bad[key]
            else:
                bad[key] = new.contiguous()
            data = save(bad)
            shutil.rmtree(root, ignore_errors=True)
            root.mkdir()
            (root / meta["safetensors"]).write_bytes(data)
            (root / "checkpoint.json").write_text(json.dumps(
                meta | {"sha256": hashlib.sha256(data).hexdigest()}))
            with pytest.raises(CheckpointError, match=key.replace(".", r"\.")):
                Brain.load(root / "checkpoint")
    COUNTS["checkpoint tensors"] = {"cases": cases, "refused": cases, "accepted": 0}
    print(f"\ncheckpoint tensors: {COUNTS['checkpoint tensors']}")


# -- DNF architecture and scenario YAML ---------------------------------------------------------
def test_fuzz_dnf_architecture(tmp_path):
    src = ROOT / "conf" / "dnf" / "joint_action.yaml"
    doc = yaml.safe_load(src.read_text())
    f0 = {k: v for k, v in doc["fields"][0].items() if k != "<<"}       # a shipped field
    f1 = {"name": "memory", "size": 20, "populations": ["a", "b"],       # one that forgets
          "forget": {"h_mono": -8.0, "r_forget": 0.02, "r_restore": 0.05}}
    small = {"name": "fuzz", "dt": 1.0, "fields": [f0, f1],
             "connections": [{"source": f"{f0['name']}.{f0['populations'][0]}",
                              "target": "memory.a", "weight": 0.5}]}
    path = tmp_path / "arch.yaml"

    def load(d):
        path.write_text(yaml.safe_dump(d))
        load_architecture(path)

    load(small)      # the valid one loads
    fuzz("DNF architecture YAML", small, load, ArchitectureError,
         optional=("name", "dt", "fields.0.size", "fields.0.shape", "fields.0.tau",
                   "fields.0.h", "fields.0.beta", "fields.0.threshold", "fields.0.output",
                   "fields.0.kernel", "fields.0.k", "fields.0.pop_sigma", "fields.0.noise",
                   "fields.0.populations", "fields.0.forget", "fields.1", "connections",
                   "connections.0.weight"),
         free=("name", "fields.0.h", "fields.0.threshold", "fields.0.kernel.A",
               "fields.0.kernel.w_inhib", "fields.0.kernel.A_inh", "fields.1",
               "connections.0.weight", "dt", "fields.0.tau", "fields.0.beta", "fields.0.k",
               "fields.0.pop_sigma", "fields.0.kernel.sigma", "fields.0.kernel.cutoff",
               "fields.0.kernel.sigma_inh", "fields.0.noise", "fields.0.size"))


def test_fuzz_scenario_yaml(tmp_path):
    from apps.joint import JointApp, validate
    from joint.scenario import load_scenario

    src = ROOT / "conf" / "scenario" / "exp2_2.yaml"
    doc = yaml.safe_load(src.read_text())
    path = tmp_path / "s.yaml"

    def load(d):
        path.write_text(yaml.safe_dump(d))
        cfg = JointApp(scenario=load_scenario(path))
        problems = validate(cfg)
        if problems:
            raise ValueError("; ".join(problems))

    load(doc)
    fuzz("scenario YAML", doc, load, ValueError,
         optional=("name", "paper", "description", "world", "partner", "done_when", "end_s",
                   "tail_s", "figures", "expect"),
         free=("name", "paper", "description", "partner.0.note", "partner.0.at",
               "partner.0.delay", "partner.0.duration", "tail_s", "end_s", "world",
               "expect.complete"))     # null: not checked


def test_fuzz_task_yaml(tmp_path):
    from selector.intentions import GOALS
    from selector.task import load_task

    src = ROOT / "conf" / "task" / "error_left.yaml"
    doc = yaml.safe_load(src.read_text())
    doc["partner"][0]["occlude"] = [10, 20]
    path = tmp_path / "t.yaml"
    goals = sorted(p.stem for p in GOALS.glob("*.yaml"))

    def load(d):
        path.write_text(yaml.safe_dump(d))
        problems = load_task(path).validate(["RK", "UK", "UL"], goals, ["EML", "ASL"])
        if problems:
            raise ValueError("; ".join(problems))

    load(doc)
    fuzz("task YAML", doc, load, ValueError,
         optional=("name", "description", "paper", "task", "goal", "partner", "needs",
                   "unlearned", "knockout", "steps", "expect", "partner.0.does",
                   "partner.0.view_deg", "partner.0.offset_cm", "partner.0.heeds_warning",
                   "partner.0.occlude"),
         free=("name", "description", "paper", "partner.0.view_deg", "partner.0.offset_cm",
               "steps", "partner.0.occlude", "goal", "expect"))


# -- command lines: Hydra configs and argparse ---------------------------------------------------
def overrides_of(cfg: dict, prefix=""):
    for k, v in cfg.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            yield from overrides_of(v, key + ".")
        else:
            yield key, v


def cli_outcome(fn, capsys) -> tuple[int, str]:
    try:
        fn()
    except SystemExit as e:
        return int(e.code or 0), capsys.readouterr().err
    return 0, capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("app", ["train", "plan", "joint", "partner"])
def test_fuzz_command_line_overrides(app, capsys, tmp_path, monkeypatch):
    """Each config key of train.py / plan.py / joint.py set to a wrong type, NaN or out of
    range on the command line: refused before Hydra starts (exit 2, one line naming the key),
    or accepted if the value is valid."""
    import importlib

    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore
    from omegaconf import OmegaConf

    from apps.cli import COMMANDS
    from runio.overrides import CONF, check_overrides

    monkeypatch.chdir(ROOT)
    module_name, schema = COMMANDS[app][:2]          # as the command registers its schema
    module = importlib.import_module(module_name)
    ConfigStore.instance().store(name=f"{app}_schema", node=getattr(module, schema))
    validate = module.validate
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        cfg = OmegaConf.to_container(compose(app))
    before = snapshot(ROOT / "conf")
    counts = {"cases": 0, "refused": 0, "accepted": 0}
    bad, accepted = [], []
    free = {"name", "data.root", "checkpoint", "goal.name", "goal.description", "scenario.name",
            "scenario.paper", "scenario.description", "architecture", "resume_dir",
            "init_from", "goal.yaw_deg", "scenario.done_when", "task.name", "task.description",
            "task.paper",
            # checked only where the pipeline runs (folders beside data.root)
            "pipeline.imitate_extra"}
    for key, value in overrides_of(cfg):
        if isinstance(value, list):
            trials = ["abc", "[abc]", "nan"]
        elif isinstance(value, bool):
            trials = ["abc", "7"]
        elif isinstance(value, int | float):
            trials = ["abc", "nan", "inf", "-1", "0", "1000000000000"]
        elif isinstance(value, str):
            trials = ["", "7"]
        else:
            trials = ["abc"]
        for t in trials:
            counts["cases"] += 1
            argv = [f"{key}={t}"] + ([f"checkpoint={REGRESSION}"]
                                     if app in ("plan", "partner") and key != "checkpoint"
                                     else [])
            code, err = cli_outcome(lambda a=argv: check_overrides(a, app, f"{app}.py",
                                                                   validate=validate), capsys)
            if code == 2:
                counts["refused"] += 1
                lines = err.strip().splitlines()
                if len(lines) != 1 or not lines[0].startswith(f"{app}.py: error:") or \
                        "Traceback" in err or "np." in err:
                    bad.append(f"{key}={t}: {err!r}")
                elif key.split(".")[-1] not in err and key not in err:
                    bad.append(f"{key}={t}: does not name the key: {err.strip()}")
                continue
            counts["accepted"] += 1
            accepted.append(f"{key}={t}")
            must = t in ("nan", "inf") or (t == "abc" and not isinstance(value, str)) or \
                (t == "[abc]")
            if code != 0 or (must and key not in free):
                bad.append(f"{key}={t}: exit {code}, accepted")
    COUNTS[f"{app}.py overrides"] = counts
    print(f"\n{app}.py overrides: {counts}")
    if os.environ.get("FUZZ_SHOW_ACCEPTED"):
        print("  accepted: " + " ".join(accepted))
    assert snapshot(ROOT / "conf") == before
    assert not bad, f"{len(bad)} of {counts['cases']}:\n" + "\n".join(bad[:40])


@pytest.mark.parametrize("argv", [
    ["--feedback", "1,x,1"], ["--feedback", "1,1"], ["--feedback", "2,0,0"],
    ["--trials", "-1"], ["--trials", "x"], ["--offsets", "nan"], ["--offsets", "99"],
    ["--noise", "-0.1"], ["--noise", "inf"], ["--seed", "-3"], ["--lead", "nan"],
    ["--decode", "max"], ["--actions", "ZZ"], ["--checkpoint", "/nonexistent"],
    ["--figure", "/nonexistent/x.png"], ["--bogus"],
])
def test_execute_cli_bad_arguments(argv, capsys, tmp_path, monkeypatch):
    from mtrnn.execute import main

    monkeypatch.chdir(tmp_path)
    argv = argv if "--checkpoint" in argv else ["--checkpoint", str(REGRESSION), *argv]
    code, err = cli_outcome(lambda: main(argv), capsys)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith("python -m mtrnn.execute: error:"), err
    assert list(tmp_path.iterdir()) == []


def test_print_counts():
    """The totals for the README (run the whole file with -s)."""
    if COUNTS:
        total = {k: sum(c[k] for c in COUNTS.values()) for k in ("cases", "refused", "accepted")}
        print(f"\nfuzz totals: {total}")

