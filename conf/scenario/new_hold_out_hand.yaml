# New (issue 20): implied by Erlhagen 2014 Sec 5.1 - the robot serves the partner's next need.
name: new_hold_out_hand
paper: "implied by Erlhagen 2014 Sec 5.1"
description: >-
  The partner's wheel is already on; he holds out his open hand. By the plan the part he needs
  next is a nut, and the robot has both: it gives him a nut (not its wheel, and not its own
  sub-task while he waits). Once he has fixed his wheel and is idle, the robot attaches its own
  wheel, then its own nut.
world:
  robot: {wheel: 1, nut: 2}
  partner: {}
  achieved: [base, wheel_H]
done_when: lower
end_s: 90
figures: [AOL_hand, CSGL_next, AEHA]
partner:
  - {do: hold_out_hand, at: 0.5, note: "holds out his hand for a piece"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5, note: "fixes his wheel with it"}
expect:
  decisions: [give_nut, attach_wheel, attach_nut]
  not_decided: [give_wheel]
  complete: true
