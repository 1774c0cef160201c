# python train.py: TPMs + MTRNN on the shipped HOAP-3 demonstrations (Arie et al. 2011 Sec 3.2.1)
defaults:
  - train_schema
  - data: hoap3
  - tpm: paper_sizes
  - model: mtrnn
  - optim: adam
  - _self_
  - experiment: null
  - override hydra/job_logging: run_log   # the printed lines also in <run dir>/<name>.log

# Every default (seed, threads, backend, device, loop.*, eval.*, ...) is a field of
# apps.train.TrainApp, the schema: this file holds only the choices of the config groups.
hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}
    subdir: ${hydra.job.num}
  job:
    name: train      # the run log's name, <run dir>/train.log (apps.cli runs every command)
    chdir: false
