"""Sweeps: a parallel sweep with Hydra's joblib launcher runs every job to a complete
summary.json, a config typo under -m stops before any job, the pipeline job writes every
headline figure into one summary.json, and the sweep report makes one table and one picture
from a sweep, finished or not, naming the jobs that failed and why."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from apps.pipeline import PipelineConfig
from apps.train import DataConfig, EvalConfig, LoopConfig, TrainApp, run

ROOT = Path(__file__).resolve().parent.parent
DEMOS = ROOT / "data" / "demos"
TINY = ["loop.epochs=20", "eval.execute=false", "eval.recognize=false", "eval.is_map_n=3",
        f"data.root={DEMOS}"]


def command(args, cwd, timeout=600):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd,
                          timeout=timeout)


@pytest.mark.parametrize("launcher,plugin", [
    ("joblib", "hydra_joblib_launcher"), ("local", "hydra_joblib_launcher"),
    ("ray_local", "hydra_ray_launcher")])     # a local Ray cluster, started by the launcher
def test_a_parallel_sweep_runs_every_job_and_is_reported(tmp_path, launcher, plugin):
    pytest.importorskip(f"hydra_plugins.{plugin}")
    sweep = tmp_path / "sweep"
    r = command([str(ROOT / "train.py"), "-m", "model.seed=0,1", f"hydra/launcher={launcher}",
                 "threads=1", *TINY, f"hydra.sweep.dir={sweep}"], tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    for job in ("0", "1"):
        s = json.loads((sweep / job / "summary.json").read_text())
        assert s["epochs"] == 20 and s["mse"] > 0 and s["backend"] == "numba"
        assert (sweep / job / "checkpoint.json").is_file()
    seeds = [(sweep / j / ".hydra" / "overrides.yaml").read_text() for j in "01"]
    assert "model.seed=0" in seeds[0] and "model.seed=1" in seeds[1]
    # a failed job and one still running beside the finished ones
    for job, log in (("2", "2026-12-16 10:00:00,000 error: optim.lr went wrong\n"), ("3", "")):
        (sweep / job / ".hydra").mkdir(parents=True)
        (sweep / job / ".hydra" / "overrides.yaml").write_text(f"- model.seed={job}\n")
        (sweep / job / "train.log").write_text(log)
    r = command(["-m", "apps.report", str(sweep)], tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].split()[:2] == ["run", "mse"]
    assert [ln.split()[0] for ln in lines[1:6]] == ["0", "1", "mean", "min", "max"]
    assert "model.seed=0" in lines[1] and "model.seed=1" in lines[2]
    assert "not finished: 2 model.seed=2: optim.lr went wrong" in r.stdout
    assert "not finished: 3 model.seed=3: no summary.json yet" in r.stdout
    assert (sweep / "report.png").stat().st_size > 10_000
    assert sorted(p.name for p in (sweep / "tb_report").iterdir()) == ["0", "1"]
    r = command(["-m", "apps.report", str(sweep), "--markdown", "--figures", "mse"], tmp_path)
    md = r.stdout.splitlines()
    mse0 = json.loads((sweep / "0" / "summary.json").read_text())["mse"]
    assert md[:2] == ["| run | mse |", "| --- | --- |"]
    assert md[2].startswith("| 0 model.seed=0") and md[2].endswith(f" | {mse0:.6f} |")


@pytest.mark.parametrize("typo,needle", [
    (["hydra/launcher=joblib", "lopp.epochs=3"], "Key 'lopp' not in 'TrainApp'"),
    (["hydra/launcher=lokal"], "Could not find 'hydra/launcher/lokal'"),
    (["hydra/launcher=joblib", "experiment=pipeline", "pipeline.goal=nowhere"],
     "pipeline.goal: unknown goal 'nowhere'"),
    (["hydra/launcher=ray_local", "loop.epochs=0"], "loop.epochs must be >= 1, got 0"),
])
def test_a_config_typo_under_a_parallel_sweep_is_one_line_before_any_job(tmp_path, typo,
                                                                         needle):
    pytest.importorskip("hydra_plugins.hydra_ray_launcher" if "ray" in typo[0]
                        else "hydra_plugins.hydra_joblib_launcher")
    r = command([str(ROOT / "train.py"), "-m", "model.seed=0,1", *typo, f"data.root={DEMOS}",
                 "hydra.sweep.dir=sweep"], tmp_path, timeout=120)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and needle in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_the_pipeline_job_writes_every_headline_figure_into_one_summary(tmp_path):
    """experiment=pipeline's stages on a small budget (the figures are not the point here):
    train, imitate RL, plan for left, and one summary.json with the headline figures."""
    cfg = TrainApp(data=DataConfig(root=str(DEMOS)), loop=LoopConfig(epochs=200),
                   eval=EvalConfig(is_map_n=5, trials=1, offsets=[0.0]),
                   pipeline=PipelineConfig(enabled=True, imitate_epochs=50,
                                           imitate_practice=1))
    s = run(cfg, tmp_path / "job", log=lambda *_: None)
    on_disk = json.loads((tmp_path / "job" / "summary.json").read_text())
    assert on_disk["pipeline"]["headline"] == pytest.approx(s["pipeline"]["headline"])
    h = s["pipeline"]["headline"]
    for k in ("mse", "mse_imitated", "executed_RK", "executed_UK", "executed_UL",
              "executed_trained", "imitated_RL", "plans_found", "plans_reached", "iis_reached",
              "recognition_first", "recognition_imitated", "is_map_x", "train_wall_s",
              "imitate_wall_s", "practice_wall_s", "plan_wall_s"):
        assert k in h, k
    assert set(s["pipeline"]["stages"]) == {"train", "imitate", "plan"}
    imitated = json.loads((tmp_path / "job" / "imitated" / "summary.json").read_text())
    assert imitated["actions"] == ["RK", "UK", "UL", "RL"] and imitated["epochs"] == 50
    assert [r["runs"] for r in imitated["practice"]["rounds"]] == [{"RL": 24}]
    # the first training's 18 sequences, the demonstrator's 3 RL and the 3 UL with a displaced U
    assert s["sequences"] == 18 and imitated["sequences"] == 24
    assert imitated["data"] == [str(DEMOS), str(DEMOS.parent / "demos_setdown")]
    meta = json.loads((tmp_path / "job" / "imitated" / "checkpoint.json").read_text())
    assert meta["config"]["optim"]["lr"] == cfg.optim.continue_lr      # not the first's 0.003
    assert (tmp_path / "job" / "plan" / "summary.json").is_file()


def test_an_optuna_search_returns_the_objective_and_reports_its_best_trial(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    sweep = tmp_path / "tune"
    r = command([str(ROOT / "train.py"), "-m", "experiment=tune", "hydra.sweeper.n_trials=3",
                 "loop.epochs=10", f"data.root={DEMOS}", f"hydra.sweep.dir={sweep}"], tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    import yaml
    best = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    mses = [json.loads((sweep / j / "summary.json").read_text())["mse"] for j in "012"]
    assert best["best_value"] == pytest.approx(min(mses))          # the returned objective
    assert set(best["best_params"]) == {"optim.lr", "loop.open_ratio"}
    out = command(["-m", "apps.report", str(sweep)], tmp_path).stdout
    assert "best trial (optuna): optim.lr=" in out and len(out.splitlines()) >= 7
    assert (sweep / "study.png").stat().st_size > 5_000


def test_an_unknown_objective_is_one_clear_error():
    from apps.cli import objective

    s = {"mse": 0.1, "pipeline": {"headline": {"imitated_RL": 0.9}}, "actions": ["RK"]}
    assert objective(s, "pipeline.headline.imitated_RL") == 0.9
    with pytest.raises(ValueError, match=r"objective 'msee': summary.json has no 'msee' "
                                         r"\(it has mse, pipeline\)"):
        objective(s, "msee")
    with pytest.raises(ValueError, match="is not a number"):
        objective(s, "actions")


def test_the_ray_cluster_config_composes_with_the_apps_config():
    """An existing Ray cluster is not started here: its config composes over the Ray
    launcher's, with the cluster's address and the cores per job; the jobs' config is the same
    as without it."""
    pytest.importorskip("hydra_plugins.hydra_ray_launcher")
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore

    from runio.overrides import CONF

    ConfigStore.instance().store(name="train_schema", node=TrainApp)
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        cfg = compose("train", overrides=["hydra/launcher=ray_cluster",
                                          "hydra.launcher.ray.init.address=head:6379"],
                      return_hydra_config=True)
        plain = compose("train")
    launcher = cfg.hydra.launcher
    assert launcher._target_.endswith("ray_launcher.RayLauncher")
    assert launcher.ray.init.address == "head:6379" and launcher.ray.remote.num_cpus == 2
    assert {k: v for k, v in cfg.items() if k != "hydra"} == dict(plain)


def test_the_slurm_launcher_config_composes_with_the_apps_config():
    """No SLURM cluster here: the launcher's config (conf/hydra/launcher/slurm.yaml) composes
    over submitit's and names its launcher; the jobs' config is the same as without it."""
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore

    from runio.overrides import CONF

    ConfigStore.instance().store(name="train_schema", node=TrainApp)
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        cfg = compose("train", overrides=["hydra/launcher=slurm"], return_hydra_config=True)
        plain = compose("train")
    launcher = cfg.hydra.launcher
    assert launcher._target_.endswith("submitit_launcher.SlurmLauncher")
    assert (launcher.cpus_per_task, launcher.mem_gb, launcher.timeout_min) == (2, 4, 60)
    assert {k: v for k, v in cfg.items() if k != "hydra"} == dict(plain)
