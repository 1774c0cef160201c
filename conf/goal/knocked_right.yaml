# The block knocked over on the right of the bench (where RK and UK leave it), robot at home.
name: knocked_right
description: block lying on its side on the right, robot at home
block_x: 0.11
block_y: -0.05
yaw_deg: 0.0
lying: true
hold: false
success: {second: K}
