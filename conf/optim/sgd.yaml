# The paper's plain gradient descent (Eq 7, 10); needs many more epochs (paper: 12000).
name: sgd
lr: 0.0005
