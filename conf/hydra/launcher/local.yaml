# Local parallel sweeps: Hydra's joblib launcher, one job per core of this machine. Give each
# job its share of the cores, e.g. on 2 cores `threads=1`:
#   pip install -e '.[sweep]'
#   python train.py -m experiment=pipeline model.seed=0,1,2,3,4,5,6,7 hydra/launcher=local threads=1
defaults:
  - joblib

n_jobs: -1
