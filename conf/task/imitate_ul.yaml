# Imitation: the demonstrator performs UL; once it is the robot's turn it enacts the same
# intention (the shared IS is the mirror: the intention that explains the partner's action is
# the one the robot itself does; Arie et al. 2011 Sec 2.2.5).
name: imitate_ul
description: the partner shows UL, the robot does the same
paper: "Arie et al. 2011 Sec 3.2.2; Erlhagen 2014 Sec 3 (ASL -> AEL)"
task: imitate
partner: [{does: UL}]
expect: {decisions: [UL], enacted: [UL], outcome: UL, decided_before_hand_over: false}
