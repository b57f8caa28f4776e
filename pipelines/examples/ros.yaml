# ROS 1 bags in place of the CSV files: the simulated demonstrator's glove and Vicon output and a
# simulated Baxter trial are recorded as bags (ros.write_bag) laid out as the glove's driver,
# vicon_bridge and the original recorder leave them, read back with the ros readers and used
# exactly as the CSV readers' output would be (mocap.align, object state, the robot's action
# instances). The glove driver publishes the firmware law's output, so the demonstrator's
# voltages go through that law (and its wiring copy) before recording. Needs the ros plugin
# (plugins/ros/packages.txt); no master, no robot.
# Run: pipe run pipelines/examples/ros.yaml
# To drive a real Baxter instead of the simulated world, add
#   live: {use: ros.baxter, with: {master_uri: http://baxter.local:11311}}
# and connect it to a baxter.execute stage: in: {..., backend: live.backend}.
pipeline: ros-bags
seed: 7
stages:
  simulate:
    use: glove.simulate
    with:
      bottles: [bottle1]
      trials: 2
      hand: ../../data/openbottle/glove/hand.yaml
      calibration: ../../data/openbottle/glove/calibration.yaml
      bottles_file: ../../data/openbottle/bottles.yaml
  csv_glove: {use: glove.read_stream, in: {directory: simulate.directory}}
  csv_vicon: {use: mocap.read_vicon, in: {directory: simulate.directory}, with: {max_gap: 0}}
  robot: {use: baxter.primitives, with: {robot_file: ../../data/robots/baxter.yaml}}
  world: {use: baxter.world}
  trial:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world}
    with: {bottle: compatibility/1, trials: 1, actions: [approach, push, twist, neutral, move, push, twist, pull]}
  csv_forces:
    use: glove.calibrate
    in: {streams: csv_glove.streams}
    with: {calibration: ../../data/openbottle/glove/calibration.yaml, firmware_quirk: true}
  # Stamped from a 2017 wall-clock second, as the lab's bags are: a bag cannot hold time 0, and the
  # simulator's recordings start there (the readers subtract the same origin).
  record_demos:
    use: ros.write_bag
    in: {streams: csv_forces.firmware_streams, mocap: csv_vicon.recordings}
    with: {time_origin: 1500000000}
  record_robot: {use: ros.write_bag, in: {log: trial.log}, with: {robot_bag: bottle64_sim}}
  # The simulator's glove rate (40 Hz); the driver's own bags are read at its IMU rate (default).
  glove: {use: ros.read_glove, in: {bags: record_demos.directory}, with: {rate: 40, time_origin: 1500000000}}
  vicon:
    use: ros.read_vicon
    in: {bags: record_demos.directory}
    with: {bodies: [wrist, bottle, lid], max_gap: 0.1, time_origin: 1500000000}
  robot_samples: {use: ros.read_robot, in: {bags: record_robot.directory}}
  align: {use: mocap.align, in: {glove: glove.streams, mocap: vicon.recordings}}
  states:
    use: mocap.object_state
    in: {demonstrations: align.demonstrations}
    with: {segments: action}
