# Error in intention (Erlhagen 2014 Sec 5.2, Silva 2016 Exp 2-2 at the bench): the shared goal is the block on
# the left, the partner lifts it and then goes to knock it over (UK). As soon as the evidence
# shows K, the partner's goal (IL: knocked_right) contradicts the shared one: EML -> the robot
# warns before the block tips; the partner stops and hands over, and the robot completes UL.
name: error_left
description: goal left, the partner starts UK, the robot warns, the partner stops, the robot does UL
paper: "Erlhagen 2014 Sec 5.2 (error monitoring); Silva 2016 Exp 2-2 (an error in intention foreseen)"
task: complete
goal: left
partner: [{does: UK, heeds_warning: true}]
expect: {decisions: [UL, warn, UL], errors: [knocked_right], enacted: [UL], goal_reached: true,
         warned_before_tip: true}
