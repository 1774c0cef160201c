"""Process-wide numeric settings, made by each application where its work starts (never at
import, so importing the library changes nothing for its caller)."""

from __future__ import annotations

import torch


def flush_denormals() -> None:
    """Flush denormal floats to zero (`torch.set_flush_denormal`). The MTRNN's softmax codes
    and the sigmoid outputs of fields far below threshold hold values below 1e-38 whose
    products the CPU multiplies tens of times slower (measured: one planner loss 45 -> 7 ms, a
    32-start plan 5.6 -> 3.0 s; 100 DNF fields x 100 neurons 16,700 -> 22,000 steps/s).
    Nothing above 1e-38 changes. The entry points and their `run` functions call it, and so
    does the test suite; a script calling the numerics directly may call it for their speed."""
    torch.set_flush_denormal(True)
