# python joint.py scenario=NAME: a joint-action scenario through conf/dnf/joint_action.yaml
defaults:
  - joint_schema
  - scenario: s51_anticipation
  - _self_
  - override hydra/job_logging: run_log   # the printed lines also in <run dir>/<name>.log

name: joint
architecture: conf/dnf/joint_action.yaml
dt_s: 0.05
seed: 0
figures: true
tensorboard: true

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_${scenario.name}
  sweep:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_multirun
    subdir: ${scenario.name}
  job:
    chdir: false
