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
  embodiment_fold1: ~
  embodiment_fold2: ~
  embodiment_fold3: ~
  embodiment_fold4: ~
  embodiment_folds: ~
  embodiment_feb17_fold1: ~
  embodiment_feb17_fold2: ~
  embodiment_feb17_fold3: ~
  embodiment_feb17_fold4: ~
  embodiment_feb17_folds: ~
  feb17_applied: ~
  bottom_up: ~
  bu_1: ~
  bu_2: ~
  bu_3: ~
  bu_4: ~
  bu_5: ~
  both_1: ~
  both_2: ~
  both_3: ~
  both_4: ~
  both_5: ~
  tables:
    in: {trials: [td_1.trials, td_2.trials, td_3.trials, td_4.trials, td_5.trials]}
