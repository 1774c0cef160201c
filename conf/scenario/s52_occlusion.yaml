# Erlhagen 2014 Sec 5.2 (Fig 6-8): understanding partially occluded actions.
name: s52_occlusion
paper: "Erlhagen 2014 Sec 5.2, Fig 6-8"
description: >-
  One wheel and both nuts lie on the robot's side, the other wheel on the partner's. A box
  hides the partner's wheel; the robot remembers it (OML). The partner's hand disappears behind
  the box: the robot sees only a reach, infers from memory and the plan that he will insert the
  wheel, and decides to give him a nut.
world:
  robot: {wheel: 1, nut: 2}
  partner: {wheel: 1}
  achieved: [base]
done_when: lower
end_s: 80
figures: [OML_partner, AOL_hand, ASHA, IL, CSGL_next, AEHA]
partner:
  - {do: occlude, parts: [wheel], at: 0.3, note: "a box hides the partner's wheel"}
  - {do: reach_hidden, part: wheel, at: 1.0, duration: 5.0,
     note: "reaches behind the box, grasps the wheel and attaches it"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5,
     note: "fixes his wheel with the nut"}
expect:
  decisions: [give_nut, attach_wheel, attach_nut]
  complete: true
