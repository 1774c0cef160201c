# Novelty: on the first model (RK, UK, UL) the partner performs RL, a composition the robot has
# not learned: R is RK's, then no single learned intention explains the L (the evidence's
# switch gain), NOVEL inhibits ASL and AEL, nothing is enacted, and the run says how to learn it.
name: novelty_rl
description: first model, the partner shows RL, flagged as unlearned, nothing enacted
paper: "Arie et al. 2011 Sec 3.2.2 (RL is new to the first model)"
task: imitate
unlearned: [RL]
partner: [{does: RL}]
expect: {novel: true, enacted: []}
