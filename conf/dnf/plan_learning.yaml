# Learning the toy vehicle's assembly plan from one demonstrated construction with NARLE's Hebbian
# rule (Sandamirskaya et al., Eq 2), run by `python -m joint.learn_plan`.
#
# What the robot sees of a demonstration: for each side of the base (R: the robot's, H: the
# partner's), the newest part there (NEWEST_*; the bare base at the start), and the part just
# added on that side (ADDED_*), shown for cos_s after the act's condition of satisfaction; the
# platform's parts (columns, top) sit on both sides. While a part is being added, the newest part
# where it goes is still the one it is added onto, so Eq 2 pairs each sub-goal with what was
# newest at its place: its immediate prerequisite. A single demonstrated order could not tell
# those from every part that merely came earlier; the place tells them apart.
#
# eps is per target neuron (`window: target`): the weights onto ADDED_*.Y learn while Y is being
# added and nothing else changes them. tau_l 5 steps (0.25 s) against a 1 s window: a paired
# weight reaches ~0.95 f f; `joint.learn_plan` keeps the pairs above 0.5. After learning, the
# newest part alone preshapes (weight 0.05: below ignition) what can be added next.
# Units and templates as conf/dnf/joint_action.yaml (dt 1 = 50 ms; a coupling of 1 ignites).
name: plan_learning
dt: 1.0
templates:
  seen: &seen {tau: 5, h: -5, beta: 4, k: 4.3, pop_sigma: 2.5,
               kernel: {A: 1.5, sigma: 2.5, w_inhib: 0.3, cutoff: 5}}
fields:
  - {<<: *seen, name: NEWEST_R, size: 100,
     populations: [base, wheel_R, wheel_H, nut_R, nut_H, col1, col2, col3, col4, top]}
  - {<<: *seen, name: NEWEST_H, size: 100,
     populations: [base, wheel_R, wheel_H, nut_R, nut_H, col1, col2, col3, col4, top]}
  - {<<: *seen, name: ADDED_R, size: 90,
     populations: [wheel_R, wheel_H, nut_R, nut_H, col1, col2, col3, col4, top]}
  - {<<: *seen, name: ADDED_H, size: 90,
     populations: [wheel_R, wheel_H, nut_R, nut_H, col1, col2, col3, col4, top]}
weights:
  - {source: NEWEST_R, target: ADDED_R, weight: 0.05, learn: {tau: 5, window: target}}
  - {source: NEWEST_H, target: ADDED_H, weight: 0.05, learn: {tau: 5, window: target}}
