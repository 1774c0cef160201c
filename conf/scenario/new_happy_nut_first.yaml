# New (issue 20): Silva 2016 Sec 5.2 (Exp 2-1) in the lower section.
name: new_happy_nut_first
paper: "implied by Silva 2016 Sec 5.2 (Exp 2-1)"
description: >-
  A happy partner (AU 12) plugs his nut onto the bare axle, before his wheel. A positive
  emotion switches the intention and means checks off, so, as with column 3 in Exp 2-1, the
  robot does not foresee the error; once the nut is in, it detects an error in execution and
  orders it undone. He removes the nut and attaches his wheel: the robot hands him a nut for
  it (serving him first), then, with him idle, attaches its own wheel and nut.
world:
  robot: {wheel: 1, nut: 2}
  partner: {wheel: 1, nut: 1}
  achieved: [base]
  face: [AU12]
done_when: lower
end_s: 120
figures: [ESL, IL, EML_intention, EML_execution, AEHA]
partner:
  - {do: insert, part: nut, at: 0.5, duration: 4.0, note: "plugs his nut on the bare axle"}
  - {do: remove, part: nut, after: "decided:order_correction", delay: 1.0,
     note: "heeds the order and takes it off"}
  - {do: insert, part: wheel, delay: 0.5, note: "attaches his wheel"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5, note: "fixes it with the nut"}
expect:
  decisions: [order_correction, give_nut, attach_wheel, attach_nut]
  errors: ["execution:nut_H"]
  not_decided: [warn_error]
  emotions: [happiness]
  complete: true
