# Silva 2016 Sec 5.2, Scenario 2-2 (Fig 11, 12b, 13b): a fearful partner's error is foreseen at
# the grasp, as an error in intention.
name: exp2_2
paper: "Silva 2016 Exp 2-2, Fig 11, 12b, 13b"
description: >-
  As 2-1, but the partner is afraid (AU 1 + 20). A negative emotion keeps every error check on:
  as soon as he grips column 3 to plug it, the robot infers the goal, finds it is not a
  possible next step (error in intention) and warns him before the error happens. He puts the
  column back and hands over column 1.
world:
  robot: {col4: 1}
  partner: {col1: 1, col2: 1, col3: 1, top: 1}
  achieved: [base, wheel_R, wheel_H, nut_R, nut_H]
  face: [AU1, AU20]
done_when: all
end_s: 140
figures: [ESL, IL, EML_intention, EML_execution, AEHA]
partner:
  - {do: hesitate, at: 0.0, duration: 4.0, note: "waits"}
  - {do: insert, part: col3, after: "decided:request_col1", delay: 1.0,
     note: "ignores the request and grips the third column to plug it"}
  - {do: place_back, part: col3, after: "decided:warn_error", delay: 0.5, interrupt: true,
     note: "heeds the warning and puts it back"}
  - {do: handover, part: col1, delay: 1.0, note: "hands over the first column"}
  - {do: insert, part: col2, after: "achieved:col1", delay: 0.5, note: "plugs the second"}
  - {do: insert, part: col3, delay: 0.5, note: "and the third"}
  - {do: insert, part: top, after: "achieved:col4", delay: 0.5, note: "places the top"}
expect:
  decisions: [request_col1, warn_error, receive_col1, insert_col4]
  errors: ["intention:insert_col3"]
  not_decided: [order_correction]
  emotions: [fear]
  complete: true
