"""MTRNN of Arie et al. (2011): model, training, execution, initial-state maps."""
