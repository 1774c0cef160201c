"""Regeneration across the workspace (`mtrnn.workspace`): the per-offset table of a model and of
the scripted teacher, and how a sweep's jobs are read."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
IMITATION = ROOT / "tests" / "data" / "imitation"


def test_teacher_reach_ends_where_the_right_carry_is_clamped():
    """The teacher's R is clamped at `TeacherConfig.min_y` so that K's left hand still reaches
    the block: from -3.5 cm the carry falls short and RK fails, while UL (no carry to the
    right) still succeeds; at +3 cm both succeed. Noisy trials with distinct seeds."""
    from mtrnn.workspace import teacher_table

    t = teacher_table(("RK", "UL"), offsets=(-3.5, 3.0), trials=2, workers=1)
    assert t == {"RK": [0, 2], "UL": [2, 2]}


def test_table_of_the_imitation_model_at_the_taught_centre(tmp_path, capsys):
    """`python -m mtrnn.workspace` on the shipped imitation model: every action, trained and
    imitated, executes at 0 cm, as the teacher does; the JSON holds the same figures."""
    from mtrnn.workspace import main

    out = tmp_path / "w.json"
    main(["--checkpoint", str(IMITATION), "--offsets", "0", "--trials", "1", "--json",
          str(out)])
    printed = capsys.readouterr().out
    s = json.loads(out.read_text())
    assert s["teacher"] == {a: [1] for a in ("RK", "RL", "UK", "UL")}
    assert s["models"][str(IMITATION)] == {a: [1] for a in ("RK", "RL", "UK", "UL")}
    assert s["worst_share"][str(IMITATION)] == 1.0
    assert "+0.0   1  1  1  1   1  1  1  1" in printed, printed


def test_a_sweep_is_read_at_each_jobs_final_model(tmp_path):
    """A pipeline sweep's job stands for its imitated model; a job without one for itself;
    folders that are not numbered jobs with a checkpoint are left out."""
    from mtrnn.workspace import runs_of

    def run(where: Path):
        where.mkdir(parents=True)
        for f in IMITATION.iterdir():
            shutil.copy(f, where / f.name)

    run(tmp_path / "0")
    run(tmp_path / "0" / "imitated")
    run(tmp_path / "10")
    (tmp_path / "2").mkdir()                  # a job that never wrote its checkpoint
    (tmp_path / ".hydra").mkdir()
    assert runs_of(tmp_path) == [tmp_path / "0" / "imitated", tmp_path / "10"]
    assert runs_of(tmp_path / "0") == [tmp_path / "0" / "imitated"]
    with pytest.raises(ValueError, match="neither a run"):
        runs_of(tmp_path / "2")
