# The mirroring method on recordings of your own instead of the simulated demonstrator: per
# trial <id>.glove.csv with its .glove.json header, <id>.vicon.csv (rigid bodies wrist, bottle,
# lid) and optionally <id>.segments.csv, all in one directory (see the README, "Your own
# recordings"). The lid mesh stays bottle 1's: set mesh.bottle (or swap the stage for
# glove.load_mesh) when yours is another bottle.
#   pipe run pipelines/mirroring-recordings.yaml --set glove.path=/data/rec --set vicon.path=/data/rec
pipeline: mirroring-recordings
extends: mirroring.yaml
stages:
  simulate: ~
  glove: {in: {directory: ~}, with: {path: recordings}}
  vicon: {in: {directory: ~}, with: {path: recordings}}
