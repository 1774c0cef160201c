# Silva 2016 Sec 5.5, Experiment 5 (Fig 21): the whole construction while the partner's emotion
# shifts from fear to neutral to happiness.
name: exp5
paper: "Silva 2016 Exp 5, Fig 21"
description: >-
  The whole toy vehicle: wheels, nuts, the four columns in order, the top. The partner starts
  afraid (the robot moves slowly and explains more), is neutral once the wheels are on, and
  happy once the middle section stands (the robot smiles too and speeds up).
world:
  robot: {nut: 2, col4: 1}
  partner: {wheel: 2, col1: 1, col2: 1, col3: 1, top: 1}
  achieved: [base]
  face: [AU1, AU20]
done_when: all
end_s: 300
figures: [ESL, IL, CSGL_done, CSGL_next, AEFA, AEHA]
partner:
  - {do: insert, part: wheel, at: 0.5, duration: 4.5, note: "grips a wheel and inserts it"}
  - {do: insert, part: nut, after: "done:give_nut", delay: 0.5, note: "takes the nut, inserts it"}
  - {do: handover, part: wheel, after: "done:request_wheel", delay: 0.5,
     note: "hands the robot a wheel"}
  - {do: face, aus: [], after: "achieved:wheel_R", delay: 0.5, note: "wheels on: neutral"}
  - {do: handover, part: col1, after: "done:request_col1", delay: 0.5,
     note: "hands over the first column"}
  - {do: insert, part: col2, after: "achieved:col1", delay: 0.5, note: "plugs the second"}
  - {do: insert, part: col3, delay: 0.5, note: "and the third"}
  - {do: face, aus: [AU12], after: "achieved:col4", delay: 0.5,
     note: "middle section done: happy"}
  - {do: insert, part: top, after: "achieved:col4", delay: 1.0, note: "places the top"}
expect:
  decisions: [give_nut, request_wheel, receive_wheel, attach_nut, request_col1, receive_col1,
              insert_col4]
  emotions: [fear, neutral, happiness]
  expressions: [neutral, happiness]
  complete: true
