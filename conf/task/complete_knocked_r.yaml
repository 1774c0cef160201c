# Completion: the shared goal is the block knocked over on the right; after R: RK.
name: complete_knocked_r
description: goal knocked_right, the partner does R and hands over, the robot completes RK
paper: "Erlhagen 2014 Sec 5.1 (anticipation)"
task: complete
goal: knocked_right
partner: [{does: R}]
expect: {decisions: [RK], enacted: [RK], goal_reached: true, decided_before_hand_over: true}
