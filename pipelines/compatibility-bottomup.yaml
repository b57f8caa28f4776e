# Table II of the compatibility paper alone: bottom-up only planning, each next action chosen
# from the haptic term (Markovian: the current action and the robot's observation). No grammar.
#   pipe run pipelines/compatibility-bottomup.yaml
pipeline: compatibility-bottomup
extends: compatibility.yaml
stages:
  corpus: ~
  grammar: ~
  grammar_drawing: ~
  grammar_scores: ~
  top_down: ~
  td: ~
  both: ~
  tables:
    in: {trials: bu.trials}
