"""What the robot's retina shows of the partner's hand beside the block (Erlhagen 2014's AOL: the
observed grip, here whether the partner's hand is at the block's side, at its height, as to push
it).

The demonstrator grips the block from the top for R, U and L, and comes to its side only to knock
it over (K): a hand at the side, level with the block, is the earliest sign of K, seen several
control steps before the block tips, earlier than the MTRNN's evidence (which tracks the
block). Read off the 16 x 12 retina classes: the hand's cells (green) level with the block
(below its top rows) and beside it, within `reach` cells, as a share of the hand's cells (green
far from the block, e.g. at the image's edge, is not at its side).
"""

from __future__ import annotations

import numpy as np

GREEN, BLUE, RED = 1, 2, 3


def hand_at_side(classes: np.ndarray, own: np.ndarray | None = None, reach: int = 4,
                 top_rows: int = 2) -> float:
    """Share of the partner's hand's cells at the block's side (0 if hand or block is not
    seen): green cells that are not the robot's own body (`own`, from its kinematics: its own
    hands are green too), level with the block below its top `top_rows` rows (a hand gripping
    the top is not at the side), outside the block's columns and within `reach` cells."""
    classes = np.asarray(classes).reshape(12, 16)
    green = classes == GREEN
    if own is not None:
        green &= ~np.asarray(own).reshape(12, 16)
    hand = np.argwhere(green)
    block = np.argwhere((classes == BLUE) | (classes == RED))
    if len(hand) == 0 or len(block) == 0:
        return 0.0
    top, bottom = block[:, 0].min() + top_rows, block[:, 0].max()
    left, right = block[:, 1].min(), block[:, 1].max()
    level = (hand[:, 0] >= top) & (hand[:, 0] <= bottom)
    beside = ((hand[:, 1] < left) & (hand[:, 1] >= left - reach)) | \
        ((hand[:, 1] > right) & (hand[:, 1] <= right + reach))
    return float((level & beside).mean())
