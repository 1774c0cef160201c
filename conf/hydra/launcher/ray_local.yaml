# Ray on this machine: the launcher starts a local Ray cluster for the sweep and stops it after
# (pip install -e '.[ray]'). One CPU per job, so give each job one thread:
#   python train.py -m experiment=pipeline model.seed=0,1,2,3,4,5,6,7 hydra/launcher=ray_local threads=1
# (plain hydra/launcher=ray is the plugin's own default: the same, with Ray's dashboard.)
defaults:
  - ray

ray:
  init:
    address: null            # start a local cluster
    include_dashboard: false
  remote:
    num_cpus: 1
