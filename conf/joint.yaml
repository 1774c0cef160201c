# python joint.py scenario=NAME: a joint-action scenario through conf/dnf/joint_action.yaml
defaults:
  - joint_schema
  - scenario: s51_anticipation
  - _self_
  - override hydra/job_logging: run_log   # the printed lines also in <run dir>/<name>.log

# Every default (architecture, dt_s, seed, figures, ...) is a field of apps.joint.JointApp.

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_${scenario.name}
  sweep:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_multirun
    subdir: ${scenario.name}
  job:
    name: joint      # the run log's name, <run dir>/joint.log (apps.cli runs every command)
    chdir: false
