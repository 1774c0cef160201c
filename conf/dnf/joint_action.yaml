# Erlhagen & Bicho's joint-action architecture (Erlhagen 2014 Fig 1, Table 1) with the emotion
# extension of Silva 2016 (Fig 1, Appendix Tables 1-2), for the toy-vehicle assembly: wheels and nuts
# (lower section), columns 1-4 (middle), the top floor. Sub-goals with _R are the robot's side,
# _H the partner's; columns 1 and 4 are the robot's, 2 and 3 the partner's, the top the partner's.
#
# Units: a coupling weight of 1 is the input that ignites a bump from rest (each field's k is
# its measured ignition amplitude), so two or three coupled sources must agree before a
# decision forms, and a single source (<= 0.5) only preshapes (it cannot even sustain a bump:
# the sustain level of the decision template is ~0.6). Templates, checked by tests/test_joint.py:
#   decision: A 1.5, sigma 2.5, w_inhib 0.3, h -5 (mono-stable, h beyond W_m: self-stabilised,
#             one winner; ignition 4.3 = k, sustain 2.6);
#   several:  the same with a 5-neuron cutoff (several self-stabilised bumps: AOL, CSGL_next);
#   memory:   Mexican hat A 2.5, sigma 2, A_inh 1.2, sigma_inh 5, cutoff 6, h -2 (bistable,
#             multi-bump: a remembered object outlives its input; vision erases it).
# Time: one Euler step dt = 1 is 50 ms of the scenario (joint.py); tau 5 = 0.25 s.
#
# Erlhagen 2014 Table 1 -> AEHA: A1 attach_wheel, A2 give_wheel, A3 receive_wheel, A4 attach_nut,
# A5 give_nut, A6 receive_nut, A7 request (one population per piece: request_wheel, ...),
# A8 point_wheel, A9 point_nut; the middle section adds insert/receive/request/point for the
# robot's columns 1 and 4, and the error responses warn_error (an anticipated error, Silva 2016
# Exp 2-2) and order_correction (an executed error, Silva 2016 Exp 2-1).
name: joint_action
dt: 1.0
templates:
  decision: &decision {tau: 5, h: -5, beta: 4, k: 4.3, pop_sigma: 2.5,
                       kernel: {A: 1.5, sigma: 2.5, w_inhib: 0.3}}
  several: &several {tau: 5, h: -5, beta: 4, k: 4.3, pop_sigma: 2.5,
                     kernel: {A: 1.5, sigma: 2.5, w_inhib: 0.3, cutoff: 5}}
  memory: &memory {tau: 5, h: -2, beta: 4, k: 2.5, pop_sigma: 2.5,
                   kernel: {kind: mexican_hat, A: 2.5, sigma: 2, A_inh: 1.2, sigma_inh: 5,
                            w_inhib: 0, cutoff: 6}}
fields:
  # observed hand actions of the partner (vision): grip types on each part, a reach whose grip is not (yet) seen,
  # placing back, removing a part, holding out the hand, no object-directed action (idle)
  - {<<: *several, name: AOL_hand, size: 190,
     populations: [above_wheel, side_wheel, above_nut, side_nut, above_col1, side_col1,
      above_col2, side_col2, above_col3, side_col3, above_col4, side_col4, above_top,
      side_top, reach, place_back, remove, hold_out_hand, idle]}
  # observed face (Silva 2016 Fig 5): a face is there
  - {<<: *several, name: AOL_face, size: 10,
     populations: [face_detected]}
  # observed facial action units / movement (Silva 2016 Appendix Table 1)
  - {<<: *several, name: AOL_eyebrows, size: 30,
     populations: [AU1, AU2, AU4]}
  # observed facial action units / movement (Silva 2016 Appendix Table 1)
  - {<<: *several, name: AOL_eyes, size: 20,
     populations: [AU5, AU7]}
  # observed facial action units / movement (Silva 2016 Appendix Table 1)
  - {<<: *several, name: AOL_mouth, size: 60,
     populations: [AU9, AU12, AU15, AU20, AU25, AU26]}
  # observed facial action units / movement (Silva 2016 Appendix Table 1)
  - {<<: *several, name: AOL_movement, size: 20,
     populations: [head_high, hand_low]}
  # action simulation of facial action sets: the AU combinations of Silva 2016 Appendix Table 2
  - {<<: *decision, name: ASFA, size: 270,
     populations: [face, s4_12_25, s4_25, s9_15, s9, s4_9, s4_5_9, s4_5, s4_7, s4_head_high,
      s1_2_5_20_26, s4_20, s1_20, s5_hand_low, s1_4_15, s1_4, s1_15, s4_15,
      s1_hand_low, s15_hand_low, s1_2, s1_2_5, s1_2_26, s1_2_5_26, s12, s1_2_12,
      s12_26]}
  # the partner's inferred emotional state (Silva 2016)
  - {<<: *decision, name: ESL, size: 70, tau: 10,
     populations: [neutral, happiness, sadness, anger, fear, surprise, disgust]}
  # objects in the robot's workspace (memory: occluded objects are remembered)
  - {<<: *memory, name: OML_robot, size: 70,
     populations: [wheel, nut, col1, col2, col3, col4, top]}
  # objects in the partner's workspace
  - {<<: *memory, name: OML_partner, size: 70,
     populations: [wheel, nut, col1, col2, col3, col4, top]}
  # sub-goals achieved (vision of the construction)
  - {<<: *memory, name: CSGL_done, size: 100,
     populations: [base, wheel_R, wheel_H, nut_R, nut_H, col1, col2, col3, col4, top]}
  # sub-goals possible next: wired by the assembly plan and the partner's inferred goal
  - {<<: *several, name: CSGL_next, size: 90,
     populations: [wheel_R, wheel_H, nut_R, nut_H, col1, col2, col3, col4, top]}
  # action simulation of hand actions: the partner's likely chain (reach-grasp-insert / -handover)
  - {<<: *decision, name: ASHA, size: 130,
     populations: [insert_wheel, handover_wheel, insert_nut, handover_nut, insert_col1,
      handover_col1, insert_col2, handover_col2, insert_col3, handover_col3,
      insert_col4, handover_col4, place_top]}
  # the partner's inferred goal
  - {<<: *decision, name: IL, size: 130,
     populations: [attach_wheel, give_wheel, attach_nut, give_nut, insert_col1, give_col1,
      insert_col2, give_col2, insert_col3, give_col3, insert_col4, give_col4,
      place_top]}
  # error in intention: an inferred goal that is not a possible next sub-goal
  - {<<: *decision, name: EML_intention, size: 130, tau: 10,
     populations: [attach_wheel, give_wheel, attach_nut, give_nut, insert_col1, give_col1,
      insert_col2, give_col2, insert_col3, give_col3, insert_col4, give_col4,
      place_top]}
  # error in means: a grip that does not serve the part's valid next use (slow: it
  # speaks only when no error in intention explains the grip first)
  - {<<: *decision, name: EML_means, size: 140, tau: 40,
     populations: [above_wheel, side_wheel, above_nut, side_nut, above_col1, side_col1,
      above_col2, side_col2, above_col3, side_col3, above_col4, side_col4, above_top,
      side_top]}
  # error in execution: a sub-goal achieved before its prerequisites
  - {<<: *decision, name: EML_execution, size: 70, tau: 10,
     populations: [nut_R, nut_H, col1, col2, col3, col4, top]}
  # slow integrator: an execution error the partner persists in (Silva 2016 Exp 3)
  - {<<: *decision, name: EML_persist, size: 10, tau: 160,
     populations: [error]}
  # the robot's goal-directed hand action (Erlhagen 2014 Table 1, extended)
  - {<<: *decision, name: AEHA, size: 200,
     populations: [attach_wheel, attach_nut, insert_col1, insert_col4, give_wheel, give_nut,
      receive_wheel, receive_nut, receive_col1, receive_col4, request_wheel,
      request_nut, request_col1, request_col4, point_wheel, point_nut, point_col1,
      point_col4, warn_error, order_correction]}
  # the robot's facial expression (Silva 2016)
  - {<<: *decision, name: AEFA, size: 30, tau: 10,
     populations: [neutral, happiness, anger]}
connections:
  # face -> facial action sets: a full match gets 1.3, each AU outside a set takes 0.8 from it, so
  # the best-matching set wins (Silva 2016 Fig 5: 1+2 -> raise eyebrows; 1+2+26 -> raise eyebrows & mouth open)
  - {source: AOL_face.face_detected, target: ASFA.face, weight: 1.3}
  - {source: AOL_eyebrows.AU1, target: ASFA, weight: -0.8}
  - {source: AOL_eyebrows.AU1, target: [ASFA.s1_20, ASFA.s1_4, ASFA.s1_15, ASFA.s1_hand_low, ASFA.s1_2], weight: 1.45}
  - {source: AOL_eyebrows.AU1, target: [ASFA.s1_4_15, ASFA.s1_2_5, ASFA.s1_2_26, ASFA.s1_2_12], weight: 1.233}
  - {source: AOL_eyebrows.AU1, target: [ASFA.s1_2_5_26], weight: 1.125}
  - {source: AOL_eyebrows.AU1, target: [ASFA.s1_2_5_20_26], weight: 1.06}
  - {source: AOL_eyebrows.AU2, target: ASFA, weight: -0.8}
  - {source: AOL_eyebrows.AU2, target: [ASFA.s1_2], weight: 1.45}
  - {source: AOL_eyebrows.AU2, target: [ASFA.s1_2_5, ASFA.s1_2_26, ASFA.s1_2_12], weight: 1.233}
  - {source: AOL_eyebrows.AU2, target: [ASFA.s1_2_5_26], weight: 1.125}
  - {source: AOL_eyebrows.AU2, target: [ASFA.s1_2_5_20_26], weight: 1.06}
  - {source: AOL_eyebrows.AU4, target: ASFA, weight: -0.8}
  - {source: AOL_eyebrows.AU4, target: [ASFA.s4_25, ASFA.s4_9, ASFA.s4_5, ASFA.s4_7, ASFA.s4_head_high, ASFA.s4_20, ASFA.s1_4, ASFA.s4_15], weight: 1.45}
  - {source: AOL_eyebrows.AU4, target: [ASFA.s4_12_25, ASFA.s4_5_9, ASFA.s1_4_15], weight: 1.233}
  - {source: AOL_eyes.AU5, target: ASFA, weight: -0.8}
  - {source: AOL_eyes.AU5, target: [ASFA.s4_5, ASFA.s5_hand_low], weight: 1.45}
  - {source: AOL_eyes.AU5, target: [ASFA.s4_5_9, ASFA.s1_2_5], weight: 1.233}
  - {source: AOL_eyes.AU5, target: [ASFA.s1_2_5_26], weight: 1.125}
  - {source: AOL_eyes.AU5, target: [ASFA.s1_2_5_20_26], weight: 1.06}
  - {source: AOL_eyes.AU7, target: ASFA, weight: -0.8}
  - {source: AOL_eyes.AU7, target: [ASFA.s4_7], weight: 1.45}
  - {source: AOL_mouth.AU9, target: ASFA, weight: -0.8}
  - {source: AOL_mouth.AU9, target: [ASFA.s9], weight: 2.1}
  - {source: AOL_mouth.AU9, target: [ASFA.s9_15, ASFA.s4_9], weight: 1.45}
  - {source: AOL_mouth.AU9, target: [ASFA.s4_5_9], weight: 1.233}
  - {source: AOL_mouth.AU12, target: ASFA, weight: -0.8}
  - {source: AOL_mouth.AU12, target: [ASFA.s12], weight: 2.1}
  - {source: AOL_mouth.AU12, target: [ASFA.s12_26], weight: 1.45}
  - {source: AOL_mouth.AU12, target: [ASFA.s4_12_25, ASFA.s1_2_12], weight: 1.233}
  - {source: AOL_mouth.AU15, target: ASFA, weight: -0.8}
  - {source: AOL_mouth.AU15, target: [ASFA.s9_15, ASFA.s1_15, ASFA.s4_15, ASFA.s15_hand_low], weight: 1.45}
  - {source: AOL_mouth.AU15, target: [ASFA.s1_4_15], weight: 1.233}
  - {source: AOL_mouth.AU20, target: ASFA, weight: -0.8}
  - {source: AOL_mouth.AU20, target: [ASFA.s4_20, ASFA.s1_20], weight: 1.45}
  - {source: AOL_mouth.AU20, target: [ASFA.s1_2_5_20_26], weight: 1.06}
  - {source: AOL_mouth.AU25, target: ASFA, weight: -0.8}
  - {source: AOL_mouth.AU25, target: [ASFA.s4_25], weight: 1.45}
  - {source: AOL_mouth.AU25, target: [ASFA.s4_12_25], weight: 1.233}
  - {source: AOL_mouth.AU26, target: ASFA, weight: -0.8}
  - {source: AOL_mouth.AU26, target: [ASFA.s12_26], weight: 1.45}
  - {source: AOL_mouth.AU26, target: [ASFA.s1_2_26], weight: 1.233}
  - {source: AOL_mouth.AU26, target: [ASFA.s1_2_5_26], weight: 1.125}
  - {source: AOL_mouth.AU26, target: [ASFA.s1_2_5_20_26], weight: 1.06}
  - {source: AOL_movement.head_high, target: ASFA, weight: -0.8}
  - {source: AOL_movement.head_high, target: [ASFA.s4_head_high], weight: 1.45}
  - {source: AOL_movement.hand_low, target: ASFA, weight: -0.8}
  - {source: AOL_movement.hand_low, target: [ASFA.s5_hand_low, ASFA.s1_hand_low, ASFA.s15_hand_low], weight: 1.45}
  # facial action sets -> emotional state
  - {source: [ASFA.face], target: ESL.neutral, weight: 1.3}
  - {source: [ASFA.s12, ASFA.s1_2_12, ASFA.s12_26], target: ESL.happiness, weight: 1.3}
  - {source: [ASFA.s1_4_15, ASFA.s1_4, ASFA.s1_15, ASFA.s4_15, ASFA.s1_hand_low, ASFA.s15_hand_low], target: ESL.sadness, weight: 1.3}
  - {source: [ASFA.s4_5, ASFA.s4_7, ASFA.s4_head_high], target: ESL.anger, weight: 1.3}
  - {source: [ASFA.s1_2_5_20_26, ASFA.s4_20, ASFA.s1_20, ASFA.s5_hand_low], target: ESL.fear, weight: 1.3}
  - {source: [ASFA.s1_2, ASFA.s1_2_5, ASFA.s1_2_26, ASFA.s1_2_5_26], target: ESL.surprise, weight: 1.3}
  - {source: [ASFA.s4_12_25, ASFA.s4_25, ASFA.s9_15, ASFA.s9, ASFA.s4_9, ASFA.s4_5_9], target: ESL.disgust, weight: 1.3}
  # observed grip -> simulated chain (Erlhagen 2014 Sec 5.1: an above grip is for attaching, a side grip for
  # handing over); context: the objects the partner can reach and the sub-goals possible next
  - {source: AOL_hand.above_wheel, target: ASHA.insert_wheel, weight: 0.9}
  - {source: AOL_hand.side_wheel, target: ASHA.handover_wheel, weight: 0.9}
  - {source: AOL_hand.above_nut, target: ASHA.insert_nut, weight: 0.9}
  - {source: AOL_hand.side_nut, target: ASHA.handover_nut, weight: 0.9}
  - {source: AOL_hand.above_col1, target: ASHA.insert_col1, weight: 0.9}
  - {source: AOL_hand.side_col1, target: ASHA.handover_col1, weight: 0.9}
  - {source: AOL_hand.above_col2, target: ASHA.insert_col2, weight: 0.9}
  - {source: AOL_hand.side_col2, target: ASHA.handover_col2, weight: 0.9}
  - {source: AOL_hand.above_col3, target: ASHA.insert_col3, weight: 0.9}
  - {source: AOL_hand.side_col3, target: ASHA.handover_col3, weight: 0.9}
  - {source: AOL_hand.above_col4, target: ASHA.insert_col4, weight: 0.9}
  - {source: AOL_hand.side_col4, target: ASHA.handover_col4, weight: 0.9}
  - {source: [AOL_hand.above_top, AOL_hand.side_top], target: ASHA.place_top, weight: 0.9}
  # a reach without a seen grip (Erlhagen 2014 Sec 5.2: behind the box) preshapes every chain; memory and
  # task knowledge decide
  - {source: AOL_hand.reach, target: ASHA, weight: 0.45}
  - {source: OML_partner.wheel, target: [ASHA.insert_wheel, ASHA.handover_wheel], weight: 0.3}
  - {source: OML_partner.nut, target: [ASHA.insert_nut, ASHA.handover_nut], weight: 0.3}
  - {source: OML_partner.col1, target: [ASHA.insert_col1, ASHA.handover_col1], weight: 0.3}
  - {source: OML_partner.col2, target: [ASHA.insert_col2, ASHA.handover_col2], weight: 0.3}
  - {source: OML_partner.col3, target: [ASHA.insert_col3, ASHA.handover_col3], weight: 0.3}
  - {source: OML_partner.col4, target: [ASHA.insert_col4, ASHA.handover_col4], weight: 0.3}
  - {source: OML_partner.top, target: [ASHA.place_top], weight: 0.3}
  - {source: CSGL_next.wheel_H, target: [ASHA.insert_wheel], weight: 0.4}
  - {source: CSGL_next.nut_H, target: [ASHA.insert_nut], weight: 0.4}
  - {source: CSGL_next.col2, target: [ASHA.insert_col2], weight: 0.4}
  - {source: CSGL_next.col3, target: [ASHA.insert_col3], weight: 0.4}
  - {source: CSGL_next.top, target: [ASHA.place_top], weight: 0.4}
  - {source: CSGL_next.wheel_R, target: [ASHA.handover_wheel], weight: 0.4}
  - {source: OML_robot.wheel, target: [ASHA.handover_wheel], weight: -0.4}
  - {source: CSGL_next.nut_R, target: [ASHA.handover_nut], weight: 0.4}
  - {source: OML_robot.nut, target: [ASHA.handover_nut], weight: -0.4}
  - {source: CSGL_next.col1, target: [ASHA.handover_col1], weight: 0.4}
  - {source: OML_robot.col1, target: [ASHA.handover_col1], weight: -0.4}
  - {source: CSGL_next.col4, target: [ASHA.handover_col4], weight: 0.4}
  - {source: OML_robot.col4, target: [ASHA.handover_col4], weight: -0.4}
  # placing back or removing ends the simulated chain
  - {source: [AOL_hand.place_back, AOL_hand.remove], target: ASHA, weight: -1.5}
  # chain -> goal (the chain's end state)
  - {source: ASHA.insert_wheel, target: IL.attach_wheel, weight: 1.3}
  - {source: ASHA.handover_wheel, target: IL.give_wheel, weight: 1.3}
  - {source: ASHA.insert_nut, target: IL.attach_nut, weight: 1.3}
  - {source: ASHA.handover_nut, target: IL.give_nut, weight: 1.3}
  - {source: ASHA.insert_col1, target: IL.insert_col1, weight: 1.3}
  - {source: ASHA.handover_col1, target: IL.give_col1, weight: 1.3}
  - {source: ASHA.insert_col2, target: IL.insert_col2, weight: 1.3}
  - {source: ASHA.handover_col2, target: IL.give_col2, weight: 1.3}
  - {source: ASHA.insert_col3, target: IL.insert_col3, weight: 1.3}
  - {source: ASHA.handover_col3, target: IL.give_col3, weight: 1.3}
  - {source: ASHA.insert_col4, target: IL.insert_col4, weight: 1.3}
  - {source: ASHA.handover_col4, target: IL.give_col4, weight: 1.3}
  - {source: ASHA.place_top, target: IL.place_top, weight: 1.3}
  # the assembly plan (Erlhagen 2014 Sec 4): what is done makes the next sub-goal possible; done is no longer next
  - {source: CSGL_done.base, target: [CSGL_next.wheel_R, CSGL_next.wheel_H], weight: 1.3}
  - {source: [CSGL_done.wheel_R], target: CSGL_next.nut_R, weight: 1.3}
  - {source: [CSGL_done.wheel_H], target: CSGL_next.nut_H, weight: 1.3}
  - {source: [CSGL_done.nut_R, CSGL_done.nut_H], target: CSGL_next.col1, weight: 0.7}
  - {source: [CSGL_done.col1], target: CSGL_next.col2, weight: 1.3}
  - {source: [CSGL_done.col2], target: CSGL_next.col3, weight: 1.3}
  - {source: [CSGL_done.col3], target: CSGL_next.col4, weight: 1.3}
  - {source: [CSGL_done.col4], target: CSGL_next.top, weight: 1.3}
  - {source: CSGL_done.wheel_R, target: CSGL_next.wheel_R, weight: -3.0}
  - {source: CSGL_done.wheel_H, target: CSGL_next.wheel_H, weight: -3.0}
  - {source: CSGL_done.nut_R, target: CSGL_next.nut_R, weight: -3.0}
  - {source: CSGL_done.nut_H, target: CSGL_next.nut_H, weight: -3.0}
  - {source: CSGL_done.col1, target: CSGL_next.col1, weight: -3.0}
  - {source: CSGL_done.col2, target: CSGL_next.col2, weight: -3.0}
  - {source: CSGL_done.col3, target: CSGL_next.col3, weight: -3.0}
  - {source: CSGL_done.col4, target: CSGL_next.col4, weight: -3.0}
  - {source: CSGL_done.top, target: CSGL_next.top, weight: -3.0}
  # anticipation: the partner's inferred goal updates what comes next before it is done (Erlhagen 2014 Sec 5.1)
  - {source: IL.attach_wheel, target: CSGL_next.nut_H, weight: 1.3}
  # error in intention (Bicho et al. 2011; Erlhagen 2014 Sec 6): an inferred goal drives its error population
  # unless the sub-goal it achieves is possible next
  - {source: IL.attach_wheel, target: EML_intention.attach_wheel, weight: 1.3}
  - {source: CSGL_next.wheel_H, target: EML_intention.attach_wheel, weight: -2.0}
  - {source: IL.give_wheel, target: EML_intention.give_wheel, weight: 1.3}
  - {source: CSGL_next.wheel_R, target: EML_intention.give_wheel, weight: -2.0}
  - {source: IL.attach_nut, target: EML_intention.attach_nut, weight: 1.3}
  - {source: CSGL_next.nut_H, target: EML_intention.attach_nut, weight: -2.0}
  - {source: IL.give_nut, target: EML_intention.give_nut, weight: 1.3}
  - {source: CSGL_next.nut_R, target: EML_intention.give_nut, weight: -2.0}
  - {source: IL.insert_col1, target: EML_intention.insert_col1, weight: 1.3}
  - {source: IL.give_col1, target: EML_intention.give_col1, weight: 1.3}
  - {source: CSGL_next.col1, target: EML_intention.give_col1, weight: -2.0}
  - {source: IL.insert_col2, target: EML_intention.insert_col2, weight: 1.3}
  - {source: CSGL_next.col2, target: EML_intention.insert_col2, weight: -2.0}
  - {source: IL.give_col2, target: EML_intention.give_col2, weight: 1.3}
  - {source: IL.insert_col3, target: EML_intention.insert_col3, weight: 1.3}
  - {source: CSGL_next.col3, target: EML_intention.insert_col3, weight: -2.0}
  - {source: IL.give_col3, target: EML_intention.give_col3, weight: 1.3}
  - {source: IL.insert_col4, target: EML_intention.insert_col4, weight: 1.3}
  - {source: IL.give_col4, target: EML_intention.give_col4, weight: 1.3}
  - {source: CSGL_next.col4, target: EML_intention.give_col4, weight: -2.0}
  - {source: IL.place_top, target: EML_intention.place_top, weight: 1.3}
  - {source: CSGL_next.top, target: EML_intention.place_top, weight: -2.0}
  # error in means: the grip is the one for the other use of the part (above = attach on the
  # partner's side, side = hand it over) than the one the plan allows now
  - {source: AOL_hand.above_wheel, target: EML_means.above_wheel, weight: 0.7}
  - {source: AOL_hand.side_wheel, target: EML_means.side_wheel, weight: 0.7}
  - {source: CSGL_next.wheel_R, target: EML_means.above_wheel, weight: 0.6}
  - {source: CSGL_next.wheel_R, target: EML_means.side_wheel, weight: -1.0}
  - {source: CSGL_next.wheel_H, target: EML_means.side_wheel, weight: 0.6}
  - {source: CSGL_next.wheel_H, target: EML_means.above_wheel, weight: -1.0}
  - {source: AOL_hand.above_nut, target: EML_means.above_nut, weight: 0.7}
  - {source: AOL_hand.side_nut, target: EML_means.side_nut, weight: 0.7}
  - {source: CSGL_next.nut_R, target: EML_means.above_nut, weight: 0.6}
  - {source: CSGL_next.nut_R, target: EML_means.side_nut, weight: -1.0}
  - {source: CSGL_next.nut_H, target: EML_means.side_nut, weight: 0.6}
  - {source: CSGL_next.nut_H, target: EML_means.above_nut, weight: -1.0}
  - {source: AOL_hand.above_col1, target: EML_means.above_col1, weight: 0.7}
  - {source: AOL_hand.side_col1, target: EML_means.side_col1, weight: 0.7}
  - {source: CSGL_next.col1, target: EML_means.above_col1, weight: 0.6}
  - {source: CSGL_next.col1, target: EML_means.side_col1, weight: -1.0}
  - {source: AOL_hand.above_col2, target: EML_means.above_col2, weight: 0.7}
  - {source: AOL_hand.side_col2, target: EML_means.side_col2, weight: 0.7}
  - {source: CSGL_next.col2, target: EML_means.side_col2, weight: 0.6}
  - {source: CSGL_next.col2, target: EML_means.above_col2, weight: -1.0}
  - {source: AOL_hand.above_col3, target: EML_means.above_col3, weight: 0.7}
  - {source: AOL_hand.side_col3, target: EML_means.side_col3, weight: 0.7}
  - {source: CSGL_next.col3, target: EML_means.side_col3, weight: 0.6}
  - {source: CSGL_next.col3, target: EML_means.above_col3, weight: -1.0}
  - {source: AOL_hand.above_col4, target: EML_means.above_col4, weight: 0.7}
  - {source: AOL_hand.side_col4, target: EML_means.side_col4, weight: 0.7}
  - {source: CSGL_next.col4, target: EML_means.above_col4, weight: 0.6}
  - {source: CSGL_next.col4, target: EML_means.side_col4, weight: -1.0}
  - {source: AOL_hand.above_top, target: EML_means.above_top, weight: 0.7}
  - {source: AOL_hand.side_top, target: EML_means.side_top, weight: 0.7}
  - {source: CSGL_next.top, target: EML_means.side_top, weight: 0.6}
  - {source: CSGL_next.top, target: EML_means.above_top, weight: -1.0}
  - {source: [EML_intention.attach_wheel, EML_intention.give_wheel, EML_intention.attach_nut, EML_intention.give_nut, EML_intention.insert_col1, EML_intention.give_col1, EML_intention.insert_col2, EML_intention.give_col2, EML_intention.insert_col3, EML_intention.give_col3, EML_intention.insert_col4, EML_intention.give_col4, EML_intention.place_top], target: EML_means, weight: -3.0}
  # error in execution: a sub-goal achieved before its prerequisites
  - {source: CSGL_done.nut_R, target: EML_execution.nut_R, weight: 1.3}
  - {source: [CSGL_done.wheel_R], target: EML_execution.nut_R, weight: -1.3}
  - {source: CSGL_done.nut_H, target: EML_execution.nut_H, weight: 1.3}
  - {source: [CSGL_done.wheel_H], target: EML_execution.nut_H, weight: -1.3}
  - {source: CSGL_done.col1, target: EML_execution.col1, weight: 2.3}
  - {source: [CSGL_done.nut_R, CSGL_done.nut_H], target: EML_execution.col1, weight: -1.0}
  - {source: CSGL_done.col2, target: EML_execution.col2, weight: 1.3}
  - {source: [CSGL_done.col1], target: EML_execution.col2, weight: -1.3}
  - {source: CSGL_done.col3, target: EML_execution.col3, weight: 1.3}
  - {source: [CSGL_done.col2], target: EML_execution.col3, weight: -1.3}
  - {source: CSGL_done.col4, target: EML_execution.col4, weight: 1.3}
  - {source: [CSGL_done.col3], target: EML_execution.col4, weight: -1.3}
  - {source: CSGL_done.top, target: EML_execution.top, weight: 1.3}
  - {source: [CSGL_done.col4], target: EML_execution.top, weight: -1.3}
  # an execution error the partner does not undo builds up slowly (tau 8 s)
  - {source: [EML_execution.nut_R, EML_execution.nut_H, EML_execution.col1, EML_execution.col2, EML_execution.col3, EML_execution.col4, EML_execution.top], target: EML_persist.error, weight: 1.3}
  # a positive emotion switches the intention and means checks off (Silva 2016 Sec 2, Exp 2-1)
  - {source: ESL.happiness, target: [EML_intention, EML_means], weight: -3.0}
  # the robot's complementary action (Erlhagen 2014 Sec 5.1): serving the partner's inferred goal needs the goal,
  # the sub-goal and the part at hand (biased 0.45 vs 0.4 towards the partner's sub-tasks);
  # its own sub-tasks need the partner to be idle (it takes the initiative when he hesitates)
  - {source: CSGL_next.wheel_R, target: AEHA.attach_wheel, weight: 0.4}
  - {source: OML_robot.wheel, target: AEHA.attach_wheel, weight: 0.4}
  - {source: AOL_hand.idle, target: AEHA.attach_wheel, weight: 0.4}
  - {source: CSGL_next.nut_R, target: AEHA.attach_nut, weight: 0.4}
  - {source: OML_robot.nut, target: AEHA.attach_nut, weight: 0.4}
  - {source: AOL_hand.idle, target: AEHA.attach_nut, weight: 0.4}
  - {source: CSGL_next.col1, target: AEHA.insert_col1, weight: 0.4}
  - {source: OML_robot.col1, target: AEHA.insert_col1, weight: 0.4}
  - {source: AOL_hand.idle, target: AEHA.insert_col1, weight: 0.4}
  - {source: CSGL_next.col4, target: AEHA.insert_col4, weight: 0.4}
  - {source: OML_robot.col4, target: AEHA.insert_col4, weight: 0.4}
  - {source: AOL_hand.idle, target: AEHA.insert_col4, weight: 0.4}
  - {source: IL.attach_wheel, target: AEHA.give_nut, weight: 0.5}
  - {source: CSGL_next.nut_H, target: AEHA.give_nut, weight: 0.45}
  - {source: OML_robot.nut, target: AEHA.give_nut, weight: 0.4}
  - {source: AOL_hand.hold_out_hand, target: [AEHA.give_wheel, AEHA.give_nut], weight: 0.5}
  - {source: CSGL_next.wheel_H, target: AEHA.give_wheel, weight: 0.45}
  - {source: OML_robot.wheel, target: AEHA.give_wheel, weight: 0.4}
  # the robot reads its partner before it takes the initiative (Silva 2016 Sec 2: its decisions
  # take in the partner's emotional state): a face in view holds the initiative back until
  # the emotional state layer has inferred a state
  - {source: AOL_face.face_detected, target: [AEHA.attach_wheel, AEHA.attach_nut, AEHA.insert_col1, AEHA.insert_col4, AEHA.request_wheel, AEHA.request_nut, AEHA.request_col1, AEHA.request_col4], weight: -0.4}
  - {source: [ESL.neutral, ESL.happiness, ESL.sadness, ESL.anger, ESL.fear, ESL.surprise, ESL.disgust], target: [AEHA.attach_wheel, AEHA.attach_nut, AEHA.insert_col1, AEHA.insert_col4, AEHA.request_wheel, AEHA.request_nut, AEHA.request_col1, AEHA.request_col4], weight: 0.4}
  # receiving what the partner hands over (prepotent: the goal and the part alone nearly decide)
  - {source: IL.give_wheel, target: AEHA.receive_wheel, weight: 0.8}
  - {source: OML_partner.wheel, target: AEHA.receive_wheel, weight: 0.3}
  - {source: CSGL_next.wheel_R, target: AEHA.receive_wheel, weight: 0.3}
  - {source: IL.give_nut, target: AEHA.receive_nut, weight: 0.8}
  - {source: OML_partner.nut, target: AEHA.receive_nut, weight: 0.3}
  - {source: CSGL_next.nut_R, target: AEHA.receive_nut, weight: 0.3}
  - {source: IL.give_col1, target: AEHA.receive_col1, weight: 0.8}
  - {source: OML_partner.col1, target: AEHA.receive_col1, weight: 0.3}
  - {source: CSGL_next.col1, target: AEHA.receive_col1, weight: 0.3}
  - {source: IL.give_col4, target: AEHA.receive_col4, weight: 0.8}
  - {source: OML_partner.col4, target: AEHA.receive_col4, weight: 0.3}
  - {source: CSGL_next.col4, target: AEHA.receive_col4, weight: 0.3}
  # requesting / pointing at a piece the robot needs from the partner's side; a surprised partner
  # gets a pointing gesture instead of a request (Silva 2016 Exp 3)
  - {source: CSGL_next.wheel_R, target: AEHA.request_wheel, weight: 0.4}
  - {source: OML_partner.wheel, target: AEHA.request_wheel, weight: 0.4}
  - {source: OML_robot.wheel, target: AEHA.request_wheel, weight: -0.8}
  - {source: CSGL_next.wheel_R, target: AEHA.point_wheel, weight: 0.4}
  - {source: OML_partner.wheel, target: AEHA.point_wheel, weight: 0.4}
  - {source: OML_robot.wheel, target: AEHA.point_wheel, weight: -0.8}
  - {source: AOL_hand.idle, target: AEHA.request_wheel, weight: 0.4}
  - {source: ESL.surprise, target: AEHA.point_wheel, weight: 0.5}
  - {source: CSGL_next.nut_R, target: AEHA.request_nut, weight: 0.4}
  - {source: OML_partner.nut, target: AEHA.request_nut, weight: 0.4}
  - {source: OML_robot.nut, target: AEHA.request_nut, weight: -0.8}
  - {source: CSGL_next.nut_R, target: AEHA.point_nut, weight: 0.4}
  - {source: OML_partner.nut, target: AEHA.point_nut, weight: 0.4}
  - {source: OML_robot.nut, target: AEHA.point_nut, weight: -0.8}
  - {source: AOL_hand.idle, target: AEHA.request_nut, weight: 0.4}
  - {source: ESL.surprise, target: AEHA.point_nut, weight: 0.5}
  - {source: CSGL_next.col1, target: AEHA.request_col1, weight: 0.4}
  - {source: OML_partner.col1, target: AEHA.request_col1, weight: 0.4}
  - {source: OML_robot.col1, target: AEHA.request_col1, weight: -0.8}
  - {source: CSGL_next.col1, target: AEHA.point_col1, weight: 0.4}
  - {source: OML_partner.col1, target: AEHA.point_col1, weight: 0.4}
  - {source: OML_robot.col1, target: AEHA.point_col1, weight: -0.8}
  - {source: AOL_hand.idle, target: AEHA.request_col1, weight: 0.4}
  - {source: ESL.surprise, target: AEHA.point_col1, weight: 0.5}
  - {source: CSGL_next.col4, target: AEHA.request_col4, weight: 0.4}
  - {source: OML_partner.col4, target: AEHA.request_col4, weight: 0.4}
  - {source: OML_robot.col4, target: AEHA.request_col4, weight: -0.8}
  - {source: CSGL_next.col4, target: AEHA.point_col4, weight: 0.4}
  - {source: OML_partner.col4, target: AEHA.point_col4, weight: 0.4}
  - {source: OML_robot.col4, target: AEHA.point_col4, weight: -0.8}
  - {source: AOL_hand.idle, target: AEHA.request_col4, weight: 0.4}
  - {source: ESL.surprise, target: AEHA.point_col4, weight: 0.5}
  - {source: ESL.surprise, target: [AEHA.request_wheel, AEHA.request_nut, AEHA.request_col1, AEHA.request_col4], weight: -0.8}
  # an angry partner does not want what the robot offers (Silva 2016 Exp 1-2)
  - {source: ESL.anger, target: [AEHA.give_wheel, AEHA.give_nut], weight: -1.5}
  # error monitoring biases the choice (Erlhagen 2014 Sec 6): an error suppresses every action (-1, the
  # prepotent complementary one included) and excites a corrective one (+2.3, net 1.3): pointing
  # at the piece already there, a warning, an order to undo
  - {source: [EML_intention.attach_wheel, EML_intention.give_wheel, EML_intention.attach_nut, EML_intention.give_nut, EML_intention.insert_col1, EML_intention.give_col1, EML_intention.insert_col2, EML_intention.give_col2, EML_intention.insert_col3, EML_intention.give_col3, EML_intention.insert_col4, EML_intention.give_col4, EML_intention.place_top, EML_means.above_wheel, EML_means.side_wheel, EML_means.above_nut, EML_means.side_nut, EML_means.above_col1, EML_means.side_col1, EML_means.above_col2, EML_means.side_col2, EML_means.above_col3, EML_means.side_col3, EML_means.above_col4, EML_means.side_col4, EML_means.above_top, EML_means.side_top, EML_execution.nut_R, EML_execution.nut_H, EML_execution.col1, EML_execution.col2, EML_execution.col3, EML_execution.col4, EML_execution.top], target: AEHA, weight: -1.0}
  - {source: EML_intention.give_wheel, target: AEHA.point_wheel, weight: 2.3}
  - {source: EML_intention.give_nut, target: AEHA.point_nut, weight: 2.3}
  - {source: EML_intention.give_col1, target: AEHA.point_col1, weight: 2.3}
  - {source: EML_intention.give_col4, target: AEHA.point_col4, weight: 2.3}
  - {source: [EML_intention.attach_wheel, EML_intention.attach_nut, EML_intention.insert_col1, EML_intention.insert_col2, EML_intention.insert_col3, EML_intention.insert_col4, EML_intention.place_top], target: AEHA.warn_error, weight: 2.3}
  - {source: [EML_means.above_wheel, EML_means.side_wheel, EML_means.above_nut, EML_means.side_nut, EML_means.above_col1, EML_means.side_col1, EML_means.above_col2, EML_means.side_col2, EML_means.above_col3, EML_means.side_col3, EML_means.above_col4, EML_means.side_col4, EML_means.above_top, EML_means.side_top], target: AEHA.warn_error, weight: 2.3}
  - {source: [EML_execution.nut_R, EML_execution.nut_H, EML_execution.col1, EML_execution.col2, EML_execution.col3, EML_execution.col4, EML_execution.top], target: AEHA.order_correction, weight: 2.3}
  # the robot's face: neutral at rest (joint.py feeds a constant 1.1), happy with a happy partner
  # (contagion), angry at a partner who persists in an error while angry (Silva 2016 Exp 3)
  - {source: ESL.happiness, target: AEFA.happiness, weight: 1.4}
  - {source: ESL.happiness, target: AEFA.neutral, weight: -1.0}
  - {source: ESL.anger, target: AEFA.anger, weight: 0.6}
  - {source: EML_persist.error, target: AEFA.anger, weight: 0.8}
  - {source: EML_persist.error, target: AEFA.neutral, weight: -1.0}
