# The neural-compatibility method on glove streams instead of the real windows files: raw glove
# and Vicon recordings (here the simulated demonstrator's, 63 demonstrations of the five bottles,
# about the real data's 65) are calibrated, the hand pose computed, and glove.windows cuts the
# paper's 159-feature pre/post-condition windows at the action segments, in the layout of
# openbottle/human/*_windows.mat. Everything after the windows is compatibility.yaml's.
#   pipe run pipelines/compatibility-recordings.yaml
# For recordings of your own, replace `simulate` as in mirroring-recordings.yaml (a directory of
# <id>.glove.csv/.json, <id>.vicon.csv with bodies wrist, bottle and lid, and <id>.segments.csv).
pipeline: compatibility-recordings
extends: compatibility.yaml
stages:
  simulate:
    use: glove.simulate
    with:
      trials: 9
      hand: ../data/openbottle/glove/hand.yaml
      calibration: ../data/openbottle/glove/calibration.yaml
      bottles_file: ../data/openbottle/bottles.yaml
  glove_streams: {use: glove.read_stream, in: {directory: simulate.directory}}
  vicon: {use: mocap.read_vicon, in: {directory: simulate.directory}, with: {max_gap: 0.1}}
  align: {use: mocap.align, in: {glove: glove_streams.streams, mocap: vicon.recordings}}
  forces:
    use: glove.calibrate
    in: {streams: glove_streams.streams}
    with: {calibration: ../data/openbottle/glove/calibration.yaml, law: exponential}
  poses:
    use: glove.hand_pose
    in: {streams: glove_streams.streams}
    with: {hand: ../data/openbottle/glove/hand.yaml, calibration_frames: 5}
  windows:
    use: glove.windows
    in: {demonstrations: align.demonstrations, poses: poses.poses, forces: forces.forces}
    with: {path: ~}
