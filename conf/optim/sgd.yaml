# The paper's plain gradient descent (Eq 7, 10), for 12000 epochs as the paper:
#   python train.py optim=sgd loop.epochs=12000
# lr 0.05 on our loss (Eq 6 per sequence): 0.0005 stays on the first plateau (MSE 0.0012 after
# 1500 epochs), 0.2 does not leave it either; at 0.05 the paper's MSE is reached by epoch ~350.
# No gradient clip and one rate for the weights and the IS, as in the paper.
name: sgd
lr: 0.05
clip: 0.0
is_lr_scale: 1.0
