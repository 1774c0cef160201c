# Silva 2016 Sec 5.4, Experiment 4 (Table 1): the lower section with a fear partner (paper:
# Scenario 4-1, 2 min 55 s).
name: exp4_fear
paper: "Silva 2016 Exp 4 Table 1, Scenario 4-1, 2 min 55 s"
description: >-
  The lower section (wheels and nuts) with the partner's face fear throughout; the inferred
  emotion sets the robot's tempo (slower, with more explanation, for fear; faster for
  happiness) and a happy partner also switches the intention and means checks off.
world:
  robot: {nut: 2}
  partner: {wheel: 2, col1: 1, col2: 1, col3: 1, col4: 1, top: 1}
  achieved: [base]
  face: [AU1, AU20]
done_when: lower
end_s: 200
figures: [ESL, IL, CSGL_next, AEHA]
partner:
  - {do: insert, part: wheel, at: 0.5, duration: 4.5, note: "grips a wheel and inserts it"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5, note: "takes the nut, inserts it"}
  - {do: handover, part: wheel, after: "done:request_wheel", delay: 0.5,
     note: "hands the robot a wheel"}
expect:
  decisions: [give_nut, request_wheel, receive_wheel, attach_nut]
  complete: true
