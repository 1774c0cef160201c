"""Where each action's initial state (IS) starts: the corners of the IS square, by the data.

With the IS units' self-excitation (`MTRNNConfig.is_self_weight`) each IS unit is a latch: the
sign of its initial potential picks one of two states the slow context then holds, so the two
units give four corners, and training hardly moves a row from one corner to another. Which
corner each action gets decides what the fourth, untaught corner generates. Arie et al. (2011,
Fig 12-14) find a compositional IS space, where RK, UK, UL and the novel RL sit as the cells of
a 2 x 2 table (first primitive x second primitive); our random starts gave one only when RK and
UL, the two actions that share no primitive, happened to start in opposite corners (1 of 5
model seeds).

`corner_layout` starts the rows at corners chosen from the teaching data alone: the
assignment of actions to distinct corners that maximises the sum over pairs of (distance
between their teaching sequences) x (Hamming distance between their corners), so the most
dissimilar actions start farthest apart. The action names are not used. For three actions
this puts the most dissimilar pair on a diagonal; with sequences that share primitives, that is
the pair that shares none, as in a 2 x 2 table.
"""

from __future__ import annotations

import itertools

import numpy as np
import torch

from mtrnn.data import Batch


def action_distances(batch: Batch, n_actions: int) -> np.ndarray:
    """(A, A) RMS distance per step and unit between actions' mean teaching codes, over the
    steps and IO units where both have targets (batch.mask), both modes together."""
    q, m = batch.q.double().numpy(), batch.mask.double().numpy()
    a_of = batch.actions.numpy()
    mean, cover = [], []
    for a in range(n_actions):
        w = m[a_of == a].sum(0)
        mean.append((q[a_of == a] * m[a_of == a]).sum(0) / np.maximum(w, 1e-12))
        cover.append(w > 0)
    D = np.zeros((n_actions, n_actions))
    for i, j in itertools.combinations(range(n_actions), 2):
        both = cover[i] & cover[j]
        D[i, j] = D[j, i] = np.sqrt(((mean[i] - mean[j]) ** 2)[both].mean()) if both.any() else 0
    return D


def corner_layout(D: np.ndarray, n_is: int, scale: float) -> torch.Tensor:
    """(A, n_is) initial potentials at corners +-scale of the IS cube, distinct per action,
    maximising sum_{a<b} D[a, b] * hamming(corner_a, corner_b); ties go to the first
    assignment in lexicographic order, so the layout is deterministic."""
    A = D.shape[0]
    corners = np.array(list(itertools.product((1.0, -1.0), repeat=n_is)))
    if A > len(corners):
        raise ValueError(f"corner layout: {A} actions do not fit the {len(corners)} corners of "
                         f"{n_is} IS units; use model.is_layout=random or more IS units")
    best, best_score = None, -np.inf
    for pick in itertools.permutations(range(len(corners)), A):
        c = corners[list(pick)]
        ham = (c[:, None, :] != c[None, :, :]).sum(-1)
        score = float((np.triu(D, 1) * ham).sum())
        if score > best_score + 1e-12:
            best, best_score = c, score
    return torch.as_tensor(best * scale)
