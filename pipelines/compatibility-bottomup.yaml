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
  td_1: ~
  td_2: ~
  td_3: ~
  td_4: ~
  td_5: ~
  both_1: ~
  both_2: ~
  both_3: ~
  both_4: ~
  both_5: ~
  tables:
    in: {trials: [bu_1.trials, bu_2.trials, bu_3.trials, bu_4.trials, bu_5.trials]}
