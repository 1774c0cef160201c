# The same with the action monitoring knocked out (EML's couplings cut): no warning, the
# partner knocks the block over and the shared goal is lost.
name: error_left_no_monitor
description: as error_left with EML knocked out, the block is knocked over
paper: "Erlhagen 2014 Sec 5.2 (error monitoring), lesioned"
task: complete
goal: left
knockout: [EML]
partner: [{does: UK, heeds_warning: true}]
expect: {errors: [], goal_reached: false, warned_before_tip: false}
