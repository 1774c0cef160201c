# python partner.py task=NAME: a joint task at the bench through conf/dnf/selector.yaml
defaults:
  - partner_schema
  - task: complete_left_u
  - _self_
  - override hydra/job_logging: run_log   # the printed lines also in <run dir>/<name>.log

# Every default is a field of apps.partner.PartnerApp.

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}_${task.name}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}
    subdir: ${task.name}
  job:
    name: partner      # the run log's name, <run dir>/partner.log (apps.cli runs every command)
    chdir: false
