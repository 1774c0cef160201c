"""Topology-preserving maps (Kohonen SOMs) that turn sensor vectors into population codes."""

from tpm.som import SOM, SOMConfig

__all__ = ["SOM", "SOMConfig"]
