# Replay pages (pipe/scene_page.h): one simulated demonstration of opening bottle 1, and one
# robot trial of the original system's scripted push-and-twist sequence on the compatibility
# paper's bottle 1 in the simulated world. The run report links both pages
# (artifacts/demo_viewer/viewer.html, artifacts/trial_viewer/trial_viewer.html); each is one file
# that opens from disk without a network. Run: pipe run pipelines/examples/viewer.yaml
pipeline: viewer
seed: 7
stages:
  simulate:
    use: glove.simulate
    with:
      bottles: [bottle1]
      trials: 1
      hand: ../../data/openbottle/glove/hand.yaml
      calibration: ../../data/openbottle/glove/calibration.yaml
      bottles_file: ../../data/openbottle/bottles.yaml
  glove:   {use: glove.read_stream, in: {directory: simulate.directory}}
  vicon:   {use: mocap.read_vicon, in: {directory: simulate.directory}, with: {max_gap: 0.1}}
  align:   {use: mocap.align, in: {glove: glove.streams, mocap: vicon.recordings}}
  forces:
    use: glove.calibrate
    in: {streams: glove.streams}
    with: {calibration: ../../data/openbottle/glove/calibration.yaml, law: exponential}
  poses:
    use: glove.hand_pose
    in: {streams: glove.streams}
    with: {hand: ../../data/openbottle/glove/hand.yaml, calibration_frames: 5}
  mesh:
    use: glove.bottle_mesh
    with: {bottle: bottle1, bottles: ../../data/openbottle/bottles.yaml}
  project:
    use: glove.project_forces
    in: {forces: forces.forces, poses: poses.poses, demonstrations: align.demonstrations, mesh: mesh.lid}
  demo_viewer:
    use: glove.viewer
    in: {demonstrations: align.demonstrations, poses: poses.poses, forces: forces.forces, lid: mesh.lid,
         body: mesh.body, vertex_forces: project.vertex_forces}
    with: {hand: ../../data/openbottle/glove/hand.yaml}

  robot: {use: baxter.primitives, with: {robot_file: ../../data/robots/baxter.yaml}}
  world: {use: baxter.world}
  trial:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world}
    with: {bottle: compatibility/1, label: scripted, trials: 1,
           actions: [approach, push, twist, neutral, move, push, twist, pull]}
  trial_viewer:
    use: baxter.trial_viewer
    in: {robot: robot.robot, world: world.world, trials: trial.trials, log: trial.log}
