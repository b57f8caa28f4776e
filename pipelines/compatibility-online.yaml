# The thesis's online learning (section 6.2, Table 7.2): the combined planner, with the grammar
# updated by every successfully executed sequence before the next trial; tabulated beside the
# combined planner without it (Table III).
#   pipe run pipelines/compatibility-online.yaml
pipeline: compatibility-online
extends: compatibility.yaml
stages:
  online: {use: grammar.online, in: {grammar: grammar.grammar, training: corpus.corpus}}
  # online_1 .. online_5 (the stage id `online` is the grammar's update above).
  execute_online:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term, grammar_update: online.update}
    with: {method: online, trials: 20}
    matrix: {bottle: {"1": compatibility/1, "2": compatibility/2, "3": compatibility/3, "4": compatibility/4, "5": compatibility/5}}
    ids: "online_{bottle}"
  tables:
    in:
      trials: [both.trials, execute_online.trials]
