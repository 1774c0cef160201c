"""Dynamic neural fields: Amari fields, kernels, couplings and YAML architectures."""

import torch

from dnf.architecture import Architecture
from dnf.config import ArchitectureConfig, ArchitectureError, FieldConfig, load
from dnf.kernel import KernelConfig

# Sigmoid outputs of fields far below threshold are denormal floats (f(-25) ~ 4e-44), which
# the CPU multiplies far slower; flushing them to zero changes nothing above 1e-38 (measured:
# 100 fields x 100 neurons 16,700 -> 22,000 steps/s, one joint-action step 106 -> 87 us).
torch.set_flush_denormal(True)

__all__ = ["Architecture", "ArchitectureConfig", "ArchitectureError", "FieldConfig",
           "KernelConfig", "load"]
