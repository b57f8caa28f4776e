# The thesis's online learning (section 6.2, Table 7.2): the combined planner, with the grammar
# updated by every successfully executed sequence before the next trial; tabulated beside the
# combined planner without it (Table III).
#   pipe run pipelines/compatibility-online.yaml
pipeline: compatibility-online
extends: compatibility.yaml
stages:
  online: {use: grammar.online, in: {grammar: grammar.grammar, training: corpus.corpus}}
  online_1: {use: baxter.execute, in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term, grammar_update: online.update}, with: {method: online, bottle: compatibility/1, trials: 20}}
  online_2: {use: baxter.execute, in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term, grammar_update: online.update}, with: {method: online, bottle: compatibility/2, trials: 20}}
  online_3: {use: baxter.execute, in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term, grammar_update: online.update}, with: {method: online, bottle: compatibility/3, trials: 20}}
  online_4: {use: baxter.execute, in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term, grammar_update: online.update}, with: {method: online, bottle: compatibility/4, trials: 20}}
  online_5: {use: baxter.execute, in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term, grammar_update: online.update}, with: {method: online, bottle: compatibility/5, trials: 20}}
  tables:
    in:
      trials: [both_1.trials, both_2.trials, both_3.trials, both_4.trials, both_5.trials,
               online_1.trials, online_2.trials, online_3.trials, online_4.trials, online_5.trials]
