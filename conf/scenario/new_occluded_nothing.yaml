# New (issue 20): the converse of Erlhagen 2014 Sec 5.2 - without a memory of a part behind the
# box, a reach behind it supports no motor simulation.
name: new_occluded_nothing
paper: "implied by Erlhagen 2014 Sec 5.2"
description: >-
  As Sec 5.2, but the robot has seen that nothing lies in the partner's workspace before the box
  hides it. The partner reaches behind the box: with no part remembered there, neither memory
  nor the plan supports a chain in ASHA, no goal is inferred and the robot gives nothing. When
  the reach ends and the partner is idle, the robot takes the initiative on its own side: it
  attaches its wheel and then its nut.
world:
  robot: {wheel: 1, nut: 2}
  partner: {}
  achieved: [base]
end_s: 60
figures: [OML_partner, AOL_hand, ASHA, IL, AEHA]
partner:
  - {do: occlude, parts: [wheel, nut], at: 0.3, note: "a box hides his (empty) workspace"}
  - {do: reach_hidden, part: wheel, at: 1.0, duration: 5.0,
     note: "reaches behind the box: there is nothing to grasp"}
expect:
  decisions: [attach_wheel, attach_nut]
  not_decided: [give_nut, give_wheel]
