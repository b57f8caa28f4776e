# The neural-compatibility method on windows cut from ROS bags as the lab recorded them (the glove
# driver's /force_msg and unstamped /tac_glove_imutracker_raw, vicon_bridge's bodies wrist, bottle
# and lid), instead of the simulated demonstrator's files: compatibility-recordings.yaml with the
# bag readers. The bags need the ground-truth segmentation (/execution_status) for glove.windows.
#   pipe run pipelines/compatibility-bags.yaml --set glove_streams.path=/data/bags --set vicon.path=/data/bags
pipeline: compatibility-bags
extends: compatibility-recordings.yaml
stages:
  simulate: ~
  glove_streams: {use: ros.read_glove, in: {directory: ~}, with: {path: bags}}
  vicon: {use: ros.read_vicon, in: {directory: ~}, with: {path: bags, bodies: [wrist, bottle, lid], max_gap: 0.1}}
