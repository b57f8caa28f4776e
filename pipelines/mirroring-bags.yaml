# The mirroring method on ROS bags as the lab recorded them, instead of the simulated
# demonstrator: one bag per demonstration with the glove driver's topics (/force_msg in newtons,
# the unstamped /tac_glove_imutracker_raw) and vicon_bridge's bodies wrist, bottle and lid
# (/vicon/<subject>/<segment>, or /tf alone). ros.read_glove resamples the two glove streams onto
# one clock (50 Hz, the driver's IMU loop); glove.calibrate passes the driver's newtons through.
#   pipe run pipelines/mirroring-bags.yaml --set glove.path=/data/bags --set vicon.path=/data/bags
pipeline: mirroring-bags
extends: mirroring.yaml
stages:
  simulate: ~
  glove: {use: ros.read_glove, in: {directory: ~}, with: {path: bags}}
  vicon: {use: ros.read_vicon, in: {directory: ~}, with: {path: bags, bodies: [wrist, bottle, lid], max_gap: 0.1}}
