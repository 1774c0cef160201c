# Completion: goal left, the partner lifts the block (U) and hands over: UL.
name: complete_left_u
description: goal left, the partner does U and hands over, the robot completes UL
paper: "Erlhagen 2014 Sec 5.1 (anticipation)"
task: complete
goal: left
partner: [{does: U}]
expect: {decisions: [UL], enacted: [UL], goal_reached: true, decided_before_hand_over: true}
