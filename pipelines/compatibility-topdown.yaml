# Table I of the compatibility paper alone: top-down only planning, the robot executing action
# sequences sampled from the grammar. The networks are not trained.
#   pipe run pipelines/compatibility-topdown.yaml
pipeline: compatibility-topdown
extends: compatibility.yaml
stages:
  windows: ~
  robot_samples: ~
  autoencoder: ~
  planner: ~
  embodiment: ~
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
