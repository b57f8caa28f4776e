# Scripted atomic-action sequences of the original system (its pipeline_test) on the simulated
# bottles of the compatibility paper, classified and tabulated. Needs only the baxter plugin.
pipeline: baxter-scripted
seed: 1
stages:
  robot: {use: baxter.primitives, with: {robot_file: ../../data/robots/baxter.yaml}}
  world: {use: baxter.world}
  bottle1:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world}
    with: {bottle: compatibility/1, label: scripted, trials: 10,
           actions: [approach, push, twist, neutral, move, push, twist, pull]}
  bottle2:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world}
    with: {bottle: compatibility/2, label: scripted, trials: 10,
           actions: [approach, pinch, twist, unpinch, move, grasp_right, twist, pull]}
  bottle5:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world}
    with: {bottle: compatibility/5, label: scripted, trials: 10,
           actions: [approach, grasp_right, twist, ungrasp_right, move, grasp_right, twist, pull]}
  tables:
    use: baxter.evaluate
    in: {trials: [bottle1.trials, bottle2.trials, bottle5.trials], world: world.world}
    with: {demonstrations: $data/openbottle/grammar}
