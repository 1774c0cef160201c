"""Dynamic neural fields: Amari fields, kernels, couplings and YAML architectures."""

from dnf.architecture import Architecture
from dnf.config import ArchitectureConfig, ArchitectureError, FieldConfig, load
from dnf.kernel import KernelConfig

__all__ = ["Architecture", "ArchitectureConfig", "ArchitectureError", "FieldConfig",
           "KernelConfig", "load"]
