# Erlhagen 2014 Sec 6 (action monitoring, Bicho et al. 2011): the partner wants to hand the robot a
# nut, but a nut is already attached on the robot's side.
name: nut_conflict
paper: "Erlhagen 2014 Sec 6"
description: >-
  The robot's wheel and nut are on, the partner's wheel too. The partner grips his nut from the
  side, to hand it over: the prepotent complementary act, receiving the nut, is suppressed by
  the error-in-intention population (IL says give nut, CSGL says the robot's nut is done), and
  the robot points at its attached nut instead. The partner then fixes his own wheel.
world:
  partner: {nut: 1}
  achieved: [base, wheel_R, nut_R, wheel_H]
done_when: lower
end_s: 40
figures: [ASHA, IL, CSGL_done, EML_intention, AEHA]
partner:
  - {do: handover, part: nut, at: 0.5, duration: 8.0, note: "holds out his nut to the robot"}
  - {do: insert, part: nut, after: "done:point_nut", delay: 0.5, interrupt: true,
     note: "understands, and attaches it on his side"}
expect:
  decisions: [point_nut]
  not_decided: [receive_nut]
  errors: ["intention:give_nut"]
  complete: true
