import os
from pathlib import Path

import pytest

from runio.process import flush_denormals

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("MUJOCO_GL", "egl")
flush_denormals()       # as every command and app run does (runio.process)


@pytest.fixture(scope="module")
def brain():
    """The regression model (tests/data/regression: RK, UK, UL); a test file's own `brain`
    fixture replaces it."""
    from mtrnn.brain import Brain
    return Brain.load(ROOT / "tests" / "data" / "regression" / "checkpoint")[0]
