# Completion: goal knocked_right; after U: UK.
name: complete_knocked_u
description: goal knocked_right, the partner does U and hands over, the robot completes UK
paper: "Erlhagen 2014 Sec 5.1 (anticipation)"
task: complete
goal: knocked_right
partner: [{does: U}]
expect: {decisions: [UK], enacted: [UK], goal_reached: true, decided_before_hand_over: true}
