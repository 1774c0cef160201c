# New (issue 20): Silva 2016 Sec 5.3 (Exp 3) in the lower section.
name: new_surprised_wheel
paper: "implied by Silva 2016 Sec 5.3 (Exp 3)"
description: >-
  The robot needs a wheel, and the partner has them; he looks surprised (AU 1 + 2) and does
  nothing. In Exp 3 a surprised partner got a pointing gesture instead of a request: here the
  robot points at his wheel rather than asking for it. He hands it over; the robot receives and
  attaches it, then its nut. He attaches his own wheel and nut.
world:
  robot: {nut: 1}
  partner: {wheel: 2, nut: 1}
  achieved: [base]
  face: [AU1, AU2]
done_when: lower
end_s: 90
figures: [ESL, AEHA]
partner:
  - {do: hesitate, at: 0.0, duration: 3.0, note: "surprised, does nothing"}
  - {do: handover, part: wheel, after: "done:point_wheel", delay: 0.5,
     note: "hands the wheel over"}
  - {do: insert, part: wheel, after: "done:attach_nut", delay: 0.5, note: "attaches his wheel"}
  - {do: insert, part: nut, delay: 0.5, note: "and his nut"}
expect:
  decisions: [point_wheel, receive_wheel, attach_nut]
  not_decided: [request_wheel]
  emotions: [surprise]
  complete: true
