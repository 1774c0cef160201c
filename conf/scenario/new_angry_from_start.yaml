# New (issue 20): Silva 2016 Sec 5.1 (Exp 1-2) with the anger shown from the start.
name: new_angry_from_start
paper: "implied by Silva 2016 Sec 5.1 (Exp 1-2)"
description: >-
  The partner is angry from the start (AU 4 + 7) and grips a wheel from above to attach it. In
  Exp 1-2 anger made the robot drop its offer of a nut and request a wheel instead; here the
  anger is there before the offer, so the robot never offers: it infers his goal and requests a
  wheel. He attaches his wheel, hands over his other wheel, then fixes his wheel with his own
  nut; the robot receives its wheel and attaches its nut.
world:
  robot: {nut: 2}
  partner: {wheel: 2, nut: 1}
  achieved: [base]
  face: [AU4, AU7]
done_when: lower
end_s: 90
figures: [ESL, IL, AEHA]
partner:
  - {do: insert, part: wheel, at: 0.5, duration: 4.5, note: "grips a wheel from above, attaches it"}
  - {do: handover, part: wheel, after: "done:request_wheel", delay: 0.5,
     note: "hands over the other wheel"}
  - {do: insert, part: nut, after: "done:receive_wheel", delay: 0.5,
     note: "fixes his wheel with his own nut"}
expect:
  decisions: [request_wheel, receive_wheel, attach_nut]
  not_decided: [give_nut, give_wheel]
  emotions: [anger]
  complete: true
