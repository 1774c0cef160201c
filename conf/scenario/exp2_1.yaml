# Silva 2016 Sec 5.2, Scenario 2-1 (Fig 10, 12a, 13a): a happy partner's error is caught only
# once it is done.
name: exp2_1
paper: "Silva 2016 Exp 2-1, Fig 10, 12a, 13a"
description: >-
  The lower section is built; the columns go in the order 1, 2, 3, 4 (1 and 4 by the robot).
  The robot asks for column 1; the happy partner ignores it and plugs column 3. A happy partner
  switches the robot's intention and means checks off, so it foresees nothing; once column 3
  is in, the execution error is detected and the robot orders the correction.
world:
  robot: {col4: 1}
  partner: {col1: 1, col2: 1, col3: 1, top: 1}
  achieved: [base, wheel_R, wheel_H, nut_R, nut_H]
  face: [AU12]
done_when: all
end_s: 120
figures: [ESL, IL, EML_intention, EML_execution, AEHA]
partner:
  - {do: hesitate, at: 0.0, duration: 4.0, note: "waits"}
  - {do: insert, part: col3, after: "decided:request_col1", delay: 1.0,
     note: "ignores the request and plugs the third column"}
  - {do: remove, part: col3, after: "decided:order_correction", delay: 1.0,
     note: "accepts the correction and takes it out"}
  - {do: handover, part: col1, delay: 1.0, note: "hands over the first column"}
  - {do: insert, part: col2, after: "achieved:col1", delay: 0.5, note: "plugs the second"}
  - {do: insert, part: col3, delay: 0.5, note: "and the third"}
  - {do: insert, part: top, after: "achieved:col4", delay: 0.5, note: "places the top"}
expect:
  decisions: [request_col1, order_correction, receive_col1, insert_col4]
  errors: ["execution:col3"]
  emotions: [happiness]
  complete: true
