# Erlhagen 2014 Sec 5.1 (Fig 4-5): selection based on an anticipatory model of action observation
# and shared task knowledge. Wheels on the partner's side, nuts on the robot's.
name: s51_anticipation
paper: "Erlhagen 2014 Sec 5.1, Fig 4-5"
description: >-
  The partner grips a wheel from above: the robot infers he will attach it and decides to give
  him a nut (the part he needs next). He puts the wheel back and hesitates: the robot takes the
  initiative and requests a wheel. He grips a wheel from the side: the robot receives it and
  attaches it. He grips the other wheel from above: the robot hands over a nut; once he has
  fixed his wheel with it, the robot attaches its own nut.
world:
  robot: {nut: 2}
  partner: {wheel: 2}
  achieved: [base]
done_when: lower
end_s: 120
partner:
  - {do: grip_above, part: wheel, at: 0.5, duration: 4.0, note: "T0: grips a wheel from above"}
  - {do: place_back, part: wheel, note: "T1: puts the wheel back"}
  - {do: hesitate, duration: 5.0, note: "and hesitates"}
  - {do: handover, part: wheel, after: "done:request_wheel", delay: 0.5,
     note: "T2: grips a wheel from the side"}
  - {do: insert, part: wheel, after: "done:receive_wheel", delay: 0.5,
     note: "T3: grips the other wheel from above and attaches it"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5,
     note: "T4: takes the nut from the robot's hand and fixes his wheel"}
expect:
  decisions: [give_nut, request_wheel, receive_wheel, give_nut, attach_nut]
  complete: true
