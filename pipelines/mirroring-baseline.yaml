# The mirroring paper's baseline alone (section 4.4, Table 1 row B): the demonstrator's wrist
# trajectory from motion capture mapped straight to the robot's end effector, with no force
# information, on the paper's three bottles. Nothing of the force pipeline runs.
#   pipe run pipelines/mirroring-baseline.yaml
pipeline: mirroring-baseline
extends: mirroring.yaml
stages:
  lid_volume: ~
  primitive_forces: ~
  plan: ~
  mirror_bottle: ~
  table1:
    in: {trials: baseline_bottle.trials}
