# The mirroring pipeline with the force/state associations solved exactly by value iteration
# instead of learnt by Q-learning (the transitions are deterministic and known from the
# demonstrations): swaps one learner for another that makes the same Q-table.
#   pipe run pipelines/mirroring-value-iteration.yaml
pipeline: mirroring-value-iteration
extends: mirroring.yaml
stages:
  learning: {use: qlearn.value_iteration, with: {discount: 0.99}}
