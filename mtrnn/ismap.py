"""Initial-state map (Arie et al. 2011 Fig 12, 14): which action each IS on a grid generates.

The grid spans the two IS units' initial *activations* over (0, 1)^2 (potential = logit); each
cell's closed-loop imagery in self mode is labelled by the primitive classifier (RK, RL, UK, UL
or X for distorted).
"""

from __future__ import annotations

import numpy as np
import torch

from mtrnn.brain import Brain

LABELS = ("RK", "RL", "UK", "UL", "X")
COLOURS = {"RK": "#d62728", "RL": "#ff7f0e", "UK": "#1f77b4", "UL": "#2ca02c", "X": "#bbbbbb"}


def grid(n: int) -> np.ndarray:
    """Cell-centre activations of an n x n grid over (0, 1)."""
    return (np.arange(n) + 0.5) / n


def is_map(brain: Brain, n: int = 21) -> dict:
    a = grid(n)
    A1, A2 = np.meshgrid(a, a, indexing="ij")
    act = np.stack([A1.ravel(), A2.ravel()], 1)
    pot = torch.as_tensor(np.log(act / (1 - act)))
    img = brain.imagine(pot, mode=1.0)
    labels = np.array([brain.classifier(P) for P in img["P"]]).reshape(n, n)
    share = {lab: float((labels == lab).mean()) for lab in LABELS}
    trained = {a: (1 / (1 + np.exp(-brain.is_of(a).cpu().numpy()))).tolist()
               for a in brain.actions}
    return {"n": n, "labels": labels.tolist(), "share": share, "is_activation": trained}


def deepest_cell(m: dict, label: str) -> np.ndarray | None:
    """The IS activations (2,) of the cell of map `m` (`is_map`) labelled `label` that lies
    farthest from every cell of another label (ties: the first in grid order): the most
    typical intention of that region, e.g. of a composition the network was never taught.
    None when no cell carries the label."""
    labels = np.array(m["labels"])
    mine, other = np.argwhere(labels == label), np.argwhere(labels != label)
    if len(mine) == 0:
        return None
    if len(other) == 0:
        return grid(m["n"])[mine[len(mine) // 2]]
    depth = np.min(np.linalg.norm(mine[:, None, :] - other[None], axis=-1), axis=1)
    return grid(m["n"])[mine[int(np.argmax(depth))]]


def figure(m: dict, title: str = "initial-state map"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    labels = np.array(m["labels"])
    n = m["n"]
    idx = np.vectorize(LABELS.index)(labels)
    fig, ax = plt.subplots(figsize=(5.2, 5))
    ax.imshow(idx.T, origin="lower", extent=(0, 1, 0, 1),
              cmap=ListedColormap([COLOURS[k] for k in LABELS]), vmin=0, vmax=len(LABELS) - 1)
    for i in range(n):
        for j in range(n):
            ax.text((i + 0.5) / n, (j + 0.5) / n, labels[i, j], ha="center", va="center",
                    fontsize=max(4, 90 // n))
    for a, (x, y) in m["is_activation"].items():
        ax.plot(x, y, "k*", ms=12)
        ax.annotate(a, (x, y), xytext=(4, 4), textcoords="offset points", weight="bold")
    ax.set_xlabel("IS unit 1 (initial activation)")
    ax.set_ylabel("IS unit 2 (initial activation)")
    share = ", ".join(f"{k} {100 * v:.0f}%" for k, v in m["share"].items() if v > 0)
    ax.set_title(f"{title}\n{share}", fontsize=9)
    fig.tight_layout()
    return fig
