# Adam (the default; mtrnn.trainer.OptimConfig holds its lr 0.003, clip 10, is_lr_scale 0.1 and
# continue_lr 0.0005, the imitation's rate).
name: adam
