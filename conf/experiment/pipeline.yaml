# @package _global_
# One job = the whole pipeline (apps/pipeline.py): train, imitate the demonstrator's RL, plan for
# goal=left and execute; one summary.json with the headline figures.
#   python train.py experiment=pipeline
#   python train.py -m experiment=pipeline model.seed=0,1,2,3,4,5,6,7
name: pipeline
pipeline:
  enabled: true
