# A goal no learned action reaches: the block held 10 cm above the bench with the robot at home.
# Planning must report it as not reached within tolerance.
name: held_up
description: block held in the air above its start, robot at home (unreachable)
block_x: 0.11
block_y: 0.017
yaw_deg: 0.0
block_lift: 0.10
hold: true
success: {second: L, min_y: 1.0}
