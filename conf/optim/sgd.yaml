# The paper's plain gradient descent (Eq 7, 10), for 12000 epochs as the paper:
#   python train.py optim=sgd loop.epochs=12000
# lr 0.02 on our loss (Eq 6 per sequence): 0.0005 with the clip stays on the first plateau
# (MSE 0.0010 after 12000 epochs); 0.05 leaves it sooner but its loss climbs again on two seeds
# of four; at 0.02 the paper's MSE is first reached at epoch 470-1900 on seeds 0-3, but the IS
# map collapses into one or two basins (docs/results.md, *The paper's plain gradient descent
# for 12000 epochs*). No gradient clip and one rate for the weights and the IS, as in the paper.
# The imitation (`experiment=imitate_rl`, the pipeline's imitation stage) continues at lr too.
name: sgd
lr: 0.02
clip: 0.0
is_lr_scale: 1.0
continue_lr: 0.02
