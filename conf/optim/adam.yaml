name: adam
lr: 0.003
clip: 10.0
is_lr_scale: 1.0
