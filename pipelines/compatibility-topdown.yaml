# Table I of the compatibility paper alone: top-down only planning, the robot executing action
# sequences sampled from the grammar. The networks are not trained.
#   pipe run pipelines/compatibility-topdown.yaml
pipeline: compatibility-topdown
extends: compatibility.yaml
stages:
  windows: ~
  robot_samples: ~
  robot_feb17: ~
  autoencoder: ~
  planner: ~
  autoencoder_fold1: ~
  planner_fold1: ~
  autoencoder_fold2: ~
  planner_fold2: ~
  autoencoder_fold3: ~
  planner_fold3: ~
  autoencoder_fold4: ~
  planner_fold4: ~
  planner_folds: ~
  embodiment: ~
  embodiment_feb17: ~
  embodiment_fold: ~
  embodiment_folds: ~
  embodiment_feb17_fold: ~
  embodiment_feb17_folds: ~
  feb17_applied: ~
  bottom_up: ~
  bu: ~
  both: ~
  tables:
    in: {trials: td.trials}
