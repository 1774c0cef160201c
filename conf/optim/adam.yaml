# Adam (the default; mtrnn.trainer.OptimConfig holds its lr, clip, is_lr_scale = 0.1).
name: adam
