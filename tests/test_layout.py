"""The corner layout of the initial states (mtrnn/layout.py): the most dissimilar actions start
in opposite corners, from the teaching data alone."""

import numpy as np
import pytest
import torch

from mtrnn.brain import TPMConfig
from mtrnn.layout import corner_layout
from mtrnn.model import MTRNNConfig
from mtrnn.trainer import build
from robots.demos import load_demos
from tests.conftest import ROOT


def test_the_most_dissimilar_pair_starts_on_a_diagonal():
    for far in ((0, 1), (0, 2), (1, 2)):
        D = np.full((3, 3), 1.0)
        np.fill_diagonal(D, 0)
        D[far], D[far[::-1]] = 2.0, 2.0
        c = corner_layout(D, n_is=2, scale=1.5).numpy()
        assert len({tuple(r) for r in c}) == 3                # distinct corners
        assert np.all(np.abs(c) == 1.5)
        i, j = far
        assert np.all(c[i] == -c[j]), (far, c)               # opposite corners
        k = ({0, 1, 2} - set(far)).pop()
        assert (c[k] != c[i]).sum() == 1 and (c[k] != c[j]).sum() == 1


def test_more_actions_than_corners_is_a_clear_error():
    with pytest.raises(ValueError, match="5 actions do not fit the 4 corners of 2 IS units"):
        corner_layout(np.ones((5, 5)), n_is=2, scale=1.0)


def test_shipped_demonstrations_put_rk_and_ul_on_a_diagonal():
    """RK and UL share no primitive; the data (not the names) puts them opposite, so the free
    corner is the one a compositional IS space gives RL (Arie et al. 2011 Fig 14)."""
    demos = load_demos(ROOT / "data/demos", actions=("RK", "UK", "UL"))
    brain, _ = build(demos, TPMConfig(), MTRNNConfig(is_layout="corners"), torch.float64)
    IS = {a: brain.is_of(a).numpy() for a in brain.actions}
    assert np.all(IS["RK"] == -IS["UL"])
    assert np.all(np.abs(IS["UK"]) == MTRNNConfig().is_init)
    random, _ = build(demos, TPMConfig(), MTRNNConfig(), torch.float64)
    # the weights are the same draw either way; only the IS rows differ
    torch.testing.assert_close(random.model.W_cc, brain.model.W_cc)
