# The paper's planning goal (Arie et al. 2011 Sec 3.2.3): the block standing in the left region,
# the robot at home, the neck settled on it. The pose is where the taught L leaves the block.
name: left
description: block standing in the left region, robot at home
block_x: 0.12
block_y: 0.054
yaw_deg: 14.0
lying: false
hold: false
success: {second: L, min_y: 0.05}
