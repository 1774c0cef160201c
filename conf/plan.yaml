# python plan.py goal=left: search the intention (IS) that reaches a goal, imagine and execute it
defaults:
  - plan_schema
  - goal: left
  - model: mtrnn
  - _self_
  - override hydra/job_logging: run_log   # the printed lines also in <run dir>/<name>.log

# Every default (checkpoint, planner.*, iis.*, feedback, lead, decode, backend, ...) is a
# field of apps.plan.PlanApp, the schema: this file holds only the config groups' choices.

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_${goal.name}
  job:
    name: plan      # the run log's name, <run dir>/plan.log (apps.cli runs every command)
    chdir: false
