# SLURM through Hydra's submitit launcher (pip install -e '.[sweep]'): one SLURM job per sweep
# job, each on `cpus_per_task` cores; give the app the same share (threads=<cpus_per_task>).
#   python train.py -m experiment=pipeline model.seed=0,1,2,3,4,5,6,7 hydra/launcher=slurm \
#       hydra.launcher.partition=<yours> threads=2
# The jobs must see this checkout (a shared filesystem) and its Python environment.
defaults:
  - submitit_slurm

timeout_min: 60          # a pipeline job takes ~2.5 min on 2 cores
cpus_per_task: 2
tasks_per_node: 1
mem_gb: 4                # a training peaks at ~0.6 GiB
nodes: 1
array_parallelism: 64
