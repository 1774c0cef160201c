# Adam (the default; mtrnn.trainer.OptimConfig holds its lr, clip, is_lr_scale).
name: adam
