# python plan.py goal=left: search the intention (IS) that reaches a goal, imagine and execute it
defaults:
  - plan_schema
  - goal: left
  - model: mtrnn
  - _self_
  - override hydra/job_logging: run_log   # the printed lines also in <run dir>/<name>.log

name: plan
checkpoint: outputs/latest
execute: true
offset_cm: 0.0
threads: 2                  # torch threads, fixed for reproducible searches
feedback: [0.3, 0.5, 0.2]   # share of the real P, Vd, Vv codes while acting (1: the paper's)
lead: 0.5                   # servo-lag lead on the arm targets (0: the paper's literal rule)
decode: inverse             # predicted P code -> arm target: inverse of Eq 1 (mean: Eq 2)
planner:
  starts: 32
  iterations: 40
  softmin: 0.02      # soft minimum over time (0: the paper's error at the min step alone)
  lr: 0.3
  optim: adam
iis:
  enabled: true
  n: 11

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_${goal.name}
  job:
    chdir: false
