# Imitation of the novel composition, after it was learned from the demonstrator alone
# (python train.py experiment=imitate_rl): the partner shows RL, the robot does RL.
name: imitate_rl
description: after imitation learning, the partner shows RL and the robot does the same
paper: "Arie et al. 2011 Sec 3.2.2, Fig 14"
task: imitate
needs: [RL]
partner: [{does: RL}]
expect: {decisions: [RL], enacted: [RL], outcome: RL, novel: false}
