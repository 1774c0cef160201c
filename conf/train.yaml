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

name: train
seed: 0
threads: 2     # torch threads and the BPTT pass's lanes, fixed: the float sums and so the model depend on it
resume: false

loop:
  epochs: 1500
  open_ratio: 0.7
  target_mse: 0.000733
  shards: 1     # the batch split over processes (mtrnn.shards): the model depends on it, not on the cores

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}_${name}
    subdir: ${hydra.job.num}
  job:
    chdir: false
