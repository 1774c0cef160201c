"""What the robot's retina shows of the partner's hand beside the block (000's AOL: the observed
grip, here whether the partner's hand is at the block's side, at its height, as to push it).

The demonstrator grips the block from the top for R, U and L, and comes to its side only to knock
it over (K): a hand at the side, level with the block, is the earliest sign of K, seen several
control steps before the block tips, earlier than the MTRNN's evidence (which tracks the
block). Read off the 16 x 12 retina classes: the hand's cells (green) level with the block's
rows and left or right of its columns, as a share of the hand's cells.
"""

from __future__ import annotations

import numpy as np

GREEN, BLUE, RED = 1, 2, 3


def hand_at_side(classes: np.ndarray) -> float:
    """Share of the hand's cells at the block's side (0 if hand or block is not seen)."""
    classes = np.asarray(classes).reshape(12, 16)
    hand = np.argwhere(classes == GREEN)
    block = np.argwhere((classes == BLUE) | (classes == RED))
    if len(hand) == 0 or len(block) == 0:
        return 0.0
    top, bottom = block[:, 0].min(), block[:, 0].max()
    left, right = block[:, 1].min(), block[:, 1].max()
    level = (hand[:, 0] >= top) & (hand[:, 0] <= bottom)
    beside = (hand[:, 1] < left) | (hand[:, 1] > right)
    return float((level & beside).mean())
