# The layers of Erlhagen & Bicho's joint-action architecture (paper 000 Fig 1, Table 1) for the
# toy-vehicle task, as fields and named populations with their source -> target couplings.
# Kernels: decision layers (AOL, ASL, IL, AEL) are self-stabilised (h beyond W_m: a decision
# needs its evidence); memory layers (OML, CSGL) use a limited-range kernel and a bistable h so
# several items are held at once. Parameters chosen here (the published tables are not
# available to us) and checked by tests/test_dnf.py's regime tests.
name: joint_action
dt: 1.0
fields:
  - name: AOL          # observed actions of the partner
    size: 120
    tau: 10
    h: -4
    populations: [grip_above_wheel, grip_side_wheel, grip_above_nut, grip_side_nut,
                  reach_wheel, reach_nut, hold_out_hand, hesitate]
    kernel: {A: 3.0, sigma: 3.0, w_inhib: 0.8, cutoff: 10}
  - name: ASL          # action simulation: the partner's likely action chain
    size: 120
    tau: 10
    h: -6
    populations: [insert_wheel, handover_wheel, insert_nut, handover_nut, place_back]
    kernel: {A: 3.0, sigma: 4.0, w_inhib: 1.0}
  - name: IL           # inferred goal of the partner
    size: 120
    tau: 15
    h: -6
    populations: [attach_wheel, give_wheel, attach_nut, give_nut]
    kernel: {A: 3.0, sigma: 4.0, w_inhib: 1.0}
  - name: OML_robot    # objects in the robot's workspace
    size: 120
    tau: 10
    h: -3
    populations: [wheel, nut, column]
    kernel: {A: 3.0, sigma: 3.0, w_inhib: 0.8, cutoff: 12}
  - name: OML_partner  # objects in the partner's workspace
    size: 120
    tau: 10
    h: -3
    populations: [wheel, nut, column]
    kernel: {A: 3.0, sigma: 3.0, w_inhib: 0.8, cutoff: 12}
  - name: CSGL_done    # sub-goals achieved
    size: 120
    tau: 10
    h: -3
    populations: [wheel1, nut1, wheel2, nut2]
    kernel: {A: 3.0, sigma: 3.0, w_inhib: 0.8, cutoff: 12}
  - name: CSGL_next    # sub-goals that may come next (wired by the assembly plan)
    size: 120
    tau: 10
    h: -6
    populations: [wheel1, nut1, wheel2, nut2]
    kernel: {A: 3.0, sigma: 3.0, w_inhib: 0.8, cutoff: 12}
  - name: AEL          # the robot's complementary action (000 Table 1)
    size: 180
    tau: 12
    h: -6
    populations: [A1_attach_wheel, A2_give_wheel, A3_receive_wheel, A4_attach_nut,
                  A5_give_nut, A6_receive_nut, A7_request_piece, A8_point_wheel, A9_point_nut]
    kernel: {A: 3.0, sigma: 4.0, w_inhib: 1.0}
connections:
  # observed grip -> simulated chain (000 Sec 4: an above grip means handing over)
  - {source: AOL.grip_side_wheel, target: ASL.insert_wheel, weight: 4.0}
  - {source: AOL.grip_above_wheel, target: ASL.handover_wheel, weight: 4.0}
  - {source: AOL.grip_side_nut, target: ASL.insert_nut, weight: 4.0}
  - {source: AOL.grip_above_nut, target: ASL.handover_nut, weight: 4.0}
  - {source: ASL.insert_wheel, target: IL.attach_wheel, weight: 4.0}
  - {source: ASL.handover_wheel, target: IL.give_wheel, weight: 4.0}
  - {source: ASL.insert_nut, target: IL.attach_nut, weight: 4.0}
  - {source: ASL.handover_nut, target: IL.give_nut, weight: 4.0}
  # the partner's goal and the objects at hand -> the robot's complementary action
  - {source: IL.attach_wheel, target: AEL.A5_give_nut, weight: 3.0}
  - {source: IL.give_wheel, target: AEL.A3_receive_wheel, weight: 3.0}
  - {source: IL.attach_nut, target: AEL.A2_give_wheel, weight: 3.0}
  - {source: IL.give_nut, target: AEL.A6_receive_nut, weight: 3.0}
  - {source: OML_robot.nut, target: AEL.A5_give_nut, weight: 2.0}
  - {source: OML_robot.wheel, target: AEL.A2_give_wheel, weight: 2.0}
  - {source: OML_robot.wheel, target: AEL.A1_attach_wheel, weight: 1.5}
  - {source: OML_robot.nut, target: AEL.A4_attach_nut, weight: 1.5}
  - {source: OML_partner.wheel, target: AEL.A7_request_piece, weight: 1.0}
  - {source: OML_partner.nut, target: AEL.A7_request_piece, weight: 1.0}
  # the assembly plan: what is done makes the next sub-goal possible
  - {source: CSGL_done.wheel1, target: CSGL_next.nut1, weight: 5.0}
  - {source: CSGL_done.nut1, target: CSGL_next.wheel2, weight: 5.0}
  - {source: CSGL_done.wheel2, target: CSGL_next.nut2, weight: 5.0}
  - {source: CSGL_next.wheel1, target: AEL.A1_attach_wheel, weight: 1.0}
  - {source: CSGL_next.nut1, target: AEL.A4_attach_nut, weight: 1.0}
  - {source: CSGL_next.wheel2, target: AEL.A1_attach_wheel, weight: 1.0}
  - {source: CSGL_next.nut2, target: AEL.A4_attach_nut, weight: 1.0}
