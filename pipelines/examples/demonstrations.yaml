# Simulated human demonstrations of opening the papers' five medicine bottles, processed end to
# end: raw glove and Vicon files are written, read back, aligned, calibrated, turned into hand
# poses and projected onto bottle 1's lid, with the lid's state; the plot shows the projected
# force and the lid angle over time. Run: pipe run pipelines/examples/demonstrations.yaml
pipeline: demonstrations
seed: 7
stages:
  simulate:
    use: glove.simulate
    with:
      bottles: [bottle1]
      trials: 3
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
  lid_angle:
    use: mocap.object_state
    in: {demonstrations: align.demonstrations}
    with: {segments: frame, normalise: false}
  states:
    use: mocap.object_state
    in: {demonstrations: align.demonstrations}
    with: {segments: action}
  plot:
    use: glove.plot
    in: {forces: project.vertex_forces, states: lid_angle.states}
