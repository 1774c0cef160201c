"""NARLE's elementary behaviour (Fig 2a): the intention node and field, the condition of
satisfaction (CoS) field preshaped by the intention's prediction, and the CoS node that ends
the behaviour; declared in YAML under `behaviors:`."""

import numpy as np
import torch

from dnf import Architecture
from dnf.config import from_dict

#: the CoS node turns the intention node off within this many steps of a match (dt 1)
WITHIN = 25


def reach(perceived_at: float, steps: int = 200):
    """An EB whose intention is 'reach 30': go for 10 steps, then the perceived state is put at
    `perceived_at` from step 40 (the arm got there, or did not)."""
    arch = Architecture(from_dict({"name": "eb", "behaviors": [{"name": "reach", "size": 50}]}),
                        dtype=torch.float64)
    arch.set_input("task", "reach_intention@30.5", 3.0)
    arch.set_input("go", "reach_intention_node", 3.0)
    node, cos_node, peak = [], [], []
    for t in range(steps):
        if t == 10:
            arch.set_input("go", None)           # the intention node holds itself on
        if t == 40:
            arch.set_input("seen", f"reach_cos@{perceived_at}", 3.0)
        arch.step()
        node.append(arch.field_u("reach_intention_node")[0] > 0)
        cos_node.append(arch.field_u("reach_cos_node")[0] > 0)
        peak.append(int(np.argmax(arch.field_u("reach_intention"))))
    return np.array(node), np.array(cos_node), arch, peak


def test_the_cos_node_ends_the_intention_within_a_stated_number_of_steps_of_a_match():
    node, cos_node, arch, peak = reach(perceived_at=30.5)
    assert node[9:40].all() and not cos_node[:40].any()
    assert peak[39] == 30                                     # the intention's parameter
    t_cos = int(np.argmax(cos_node))
    t_off = 40 + int(np.argmin(node[40:]))
    assert 40 < t_cos < t_off <= 40 + WITHIN
    assert not node[t_off:].any()                             # ended, and stays ended
    assert arch.field_u("reach_intention").max() < 0


def test_without_a_match_the_intention_persists():
    node, cos_node, arch, _ = reach(perceived_at=10.5)        # seen elsewhere: no CoS
    assert node[9:].all() and not cos_node.any()
    assert arch.field_u("reach_intention").max() > 0
