# The paper's plain gradient descent (Eq 7, 10); needs many more epochs (paper: 12000).
name: sgd
lr: 0.0005
is_lr_scale: 1.0   # one learning rate for the weights and the IS, as in the paper
