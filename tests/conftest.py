import os
from pathlib import Path

from runio.process import flush_denormals

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("MUJOCO_GL", "egl")
flush_denormals()       # as every command and app run does (runio.process)
