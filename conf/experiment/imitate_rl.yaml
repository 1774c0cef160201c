# @package _global_
# Imitation of a novel composition (Arie et al. 2011 Sec 3.2.2, Fig 14): continue the RK/UK/UL
# model of outputs/latest with the demonstrator's RL sequences added (never the robot's own RL),
# then execute RL in self mode in the simulator.
#   python train.py experiment=imitate_rl
name: imitate_rl
init_from: outputs/latest
data:
  actions: [RK, UK, UL, RL]
  observe_only: [RL]
  # and the robot's own UL with U setting the block down to the right (not in the paper): L
  # then grasps the block elsewhere than where the action began, as it must after R
  # (docs/mtrnn.md, *Imitation*; python -m robots.record corpus=setdown)
  extra: [demos_setdown]    # data/demos_setdown, beside data.root
loop:
  epochs: 750
# the first training's corrective rounds are not run again (mtrnn/corrective.py)
corrective:
  rounds: 0
# then the robot practises RL: it acts it out at placements halfway between the evaluation's,
# keeps the runs that worked as its own sequences and trains on them, 4 rounds (not in the
# paper; mtrnn/practice.py, docs/mtrnn.md *Practice*). Where none has worked yet it replays
# those from 0.5 cm away (practice.transfer_cm), and a round that leaves over 5 % of the IS
# map distorted (practice.max_x) is trained again with half the epochs, then undone
practice:
  rounds: 4
# the optimizer's continuation rate (conf/optim/*.yaml; Adam 0.0005, a gentle continuation);
# `optim.lr=...` after the experiment still sets the imitation's rate itself
optim:
  lr: ${optim.continue_lr}
