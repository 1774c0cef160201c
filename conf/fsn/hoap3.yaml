# NARLE's functional systems network on the HOAP-3 (Sandamirskaya et al., Fig 6; run by
# `python -m selector.fsn_app`): the behaviours are the learned MTRNN intentions, each enacted
# in the simulator; a behaviour's condition of satisfaction is the goal's outcome predicate read
# at every control step. The FS neurons' constants are dnf.functional_system.FSConfig's (the
# paper gives none); an FS's expected duration tau is the longest taught intention plus 2
# control steps (selector.fsn_task.Hoap3Task.tau).
#
# The episodes: learn an intention for the goal; then, with the block knocked over whenever it
# is lifted higher than knock.above_cm (an experimenter's perturbation: it breaks U, not R or
# L), the learned FS times out and an alternative is learned; then both are reused, without
# learning, with the perturbation off and on.
goal: left
fs: {w_p: 1.0, w_a: 1.5, w_f: -3.0, w_s: -3.0, w_state: 0.5, w_motivation: 0.5, w_goal: 1.0,
     beta: 8.0, x0: 0.75, th: 0.5, sigma: 0.0}
max_steps_per_tau: 20        # an episode's step budget, in units of tau
knock: {above_cm: 3.0, torque_nm: 0.5}
episodes:
  - {name: learn, knock: false, learn: true}
  - {name: knocked, knock: true, learn: true}
  - {name: restored, knock: false, learn: false}
  - {name: knocked_again, knock: true, learn: false}
