# Completion (Erlhagen 2014 Sec 5.1, anticipation, at the bench): the shared goal is the block on the left;
# the partner moves it right (R) and hands over. Of the intentions that start with R, the one
# that reaches the goal is RL: decided while the partner is still moving, enacted from its
# second primitive on the block where the partner left it.
name: complete_left_r
description: goal left, the partner does R and hands over, the robot completes RL
paper: "Erlhagen 2014 Sec 5.1 (anticipation); the toolkit's design Sec 8"
task: complete
goal: left
needs: [RL]
partner: [{does: R}]
expect: {decisions: [RL], enacted: [RL], goal_reached: true, decided_before_hand_over: true}
