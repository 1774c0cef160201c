# @package _global_
# Hyperparameter search with Optuna (Hydra's optuna sweeper; pip install -e '.[sweep]'):
# 20 trials of a 300-epoch training over the learning rate and the open ratio, minimising the
# paper's open-loop MSE. The best trial is in <sweep dir>/optimization_results.yaml, the table
# and picture of all trials from `python -m apps.report <sweep dir>`.
#   python train.py -m experiment=tune
#   python train.py -m experiment=tune objective=pipeline.headline.executed_trained \
#       experiment=pipeline hydra.sweeper.direction=maximize      # on a pipeline figure
defaults:
  - override /hydra/sweeper: optuna

name: tune
objective: mse
loop:
  epochs: 300
eval:
  execute: false
  recognize: false
  is_map_n: 5

hydra:
  sweeper:
    direction: minimize
    n_trials: 20
    n_jobs: 1
    sampler:
      seed: 0
    params:
      optim.lr: tag(log, interval(0.0005, 0.01))
      loop.open_ratio: interval(0.5, 1.0)
