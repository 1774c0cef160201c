# Silva 2016 Sec 5.1, Scenario 1-1 (Fig 6, 8a, 9a): a neutral partner.
name: exp1_1
paper: "Silva 2016 Exp 1-1, Fig 6, 8a, 9a"
description: >-
  Nuts on the robot's side; wheels, columns and the top on the partner's. The partner grips a
  wheel: the robot infers he will insert it and hands him a nut, which he accepts and inserts.
  His face stays neutral throughout (ESL: neutral).
world: &world
  robot: {nut: 2}
  partner: {wheel: 2, col1: 1, col2: 1, col3: 1, col4: 1, top: 1}
  achieved: [base]
  face: []
done_when: lower
end_s: 90
figures: [ESL, ASHA, IL, CSGL_next, AEHA]
partner:
  - {do: insert, part: wheel, at: 0.5, duration: 4.5, note: "grips a wheel and inserts it"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5, note: "accepts the nut, inserts it"}
  - {do: handover, part: wheel, after: "done:request_wheel", delay: 0.5,
     note: "hands the robot a wheel"}
expect:
  decisions: [give_nut, request_wheel, receive_wheel, attach_nut]
  emotions: [neutral]
  complete: true
