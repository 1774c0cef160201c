# Silva 2016 Sec 5.1, Scenario 1-2 (Fig 7, 8b, 9b): the partner is angry at the offered nut.
name: exp1_2
paper: "Silva 2016 Exp 1-2, Fig 7, 8b, 9b"
description: >-
  As 1-1, but the partner has a nut of his own, hidden from the robot. He grips a wheel: the
  robot decides to give him a nut and says so; he shows anger (AU 4 + 5). The robot understands
  he does not want the nut, drops that decision and asks him for a wheel instead.
world:
  robot: {nut: 2}
  partner: {wheel: 2, nut: 1, col1: 1, col2: 1, col3: 1, col4: 1, top: 1}
  hidden: {nut: 1}
  achieved: [base]
  face: []
done_when: lower
end_s: 90
figures: [ESL, ASHA, IL, CSGL_next, AEHA]
partner:
  - {do: insert, part: wheel, at: 0.5, duration: 4.5, note: "T1: grips a wheel and inserts it"}
  - {do: face, aus: [AU4, AU5], after: "decided:give_nut", delay: 0.5,
     note: "T2: anger at the robot's offer"}
  - {do: face, aus: [], after: "decided:request_wheel", delay: 1.0, note: "calms down"}
  - {do: handover, part: wheel, after: "done:request_wheel", delay: 0.5,
     note: "T3: hands the robot a wheel"}
  - {do: insert, part: nut, after: "done:receive_wheel", delay: 0.5,
     note: "fixes his wheel with his own nut"}
expect:
  decisions: [give_nut, request_wheel, receive_wheel, attach_nut]
  emotions: [neutral, anger, neutral]
  complete: true
