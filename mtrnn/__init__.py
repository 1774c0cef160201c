"""MTRNN of Arie et al. (2011): model, training, execution, initial-state maps."""

import torch

# Softmax codes hold values far below 1e-38 whose products are denormal floats, which the CPU
# multiplies tens of times slower (measured: one planner loss 45 -> 7 ms, a 32-start plan
# 5.6 -> 3.0 s). Flushing them to zero changes nothing above 1e-38.
torch.set_flush_denormal(True)
