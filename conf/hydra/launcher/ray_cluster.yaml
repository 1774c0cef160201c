# An existing Ray cluster (pip install -e '.[ray]' on every node): `ray start --head` on one
# machine, `ray start --address=<head>:6379` on the others, then from any of them
#   python train.py -m experiment=pipeline model.seed=0,1,2,3,4,5,6,7 hydra/launcher=ray_cluster \
#       hydra.launcher.ray.init.address=<head>:6379 threads=2
# Every node must see this checkout at the same path (a shared filesystem) and its Python
# environment; each job asks for `num_cpus` cores, so give the app the same share (threads=).
defaults:
  - ray

ray:
  init:
    address: auto            # the cluster this machine has joined; or <head>:6379
  remote:
    num_cpus: 2
