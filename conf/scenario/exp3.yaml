# Silva 2016 Sec 5.3, Experiment 3 (Fig 14-20): an angry partner persists in an error.
name: exp3
paper: "Silva 2016 Exp 3, Fig 14-20"
description: >-
  As 2-2 with an angry partner (AU 4 + 7). The robot asks for column 1; he grips column 3: the
  robot warns him (error in intention). He plugs it anyway: the robot orders the correction
  (error in execution). He persists; the error builds up in EML_persist and the robot, facing
  an angry partner, shows an angry face and explains again. He is surprised (AU 1 + 2), takes
  the column out; the robot's face turns neutral and it asks again for column 1; surprised
  again, he gets a pointing gesture at column 1 instead, and hands it over.
world:
  robot: {col4: 1}
  partner: {col1: 1, col2: 1, col3: 1, top: 1}
  achieved: [base, wheel_R, wheel_H, nut_R, nut_H]
  face: [AU4, AU7]
done_when: all
end_s: 160
figures: [ESL, EML_intention, EML_execution, EML_persist, AEFA, AEHA]
partner:
  - {do: hesitate, at: 0.0, duration: 4.0, note: "T1: waits"}
  - {do: insert, part: col3, after: "decided:request_col1", delay: 1.0, duration: 6.0,
     note: "T2: grips the third column and, warned, plugs it anyway"}
  - {do: hesitate, duration: 60.0, note: "T4: persists, ignoring the robot"}
  - {do: face, aus: [AU1, AU2], after: "expressed:anger", delay: 1.0,
     note: "T6: surprised by the robot's anger"}
  - {do: remove, part: col3, delay: 1.0, interrupt: true, note: "takes the column out"}
  - {do: face, aus: [], after: started, delay: 0.3, note: "calms down"}
  - {do: face, aus: [AU1, AU2], after: "decided:request_col1", delay: 0.5,
     note: "T7: surprised by the request"}
  - {do: handover, part: col1, after: "decided:point_col1", delay: 1.0,
     note: "T8: hands over the first column"}
  - {do: face, aus: [], after: "started", delay: 0.5}
  - {do: insert, part: col2, after: "achieved:col1", delay: 0.5, note: "plugs the second"}
  - {do: insert, part: col3, delay: 0.5, note: "and the third"}
  - {do: insert, part: top, after: "achieved:col4", delay: 0.5, note: "places the top"}
expect:
  decisions: [request_col1, warn_error, order_correction, request_col1, point_col1,
              receive_col1, insert_col4]
  errors: ["intention:insert_col3", "execution:col3"]
  expressions: [neutral, anger, neutral]
  complete: true
