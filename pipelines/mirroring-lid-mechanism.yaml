# mirroring.yaml with the bottle-1 lid on its lock mechanism in the FEM (issue 16 item 3) instead
# of clamped at its base: the lid rides the lock's axial spring (lid_stiffness, bottoming out
# after lid_travel), the thread's lugs hold it from above and the neck radially, and the thread
# resists turns with thread_torque, all read from baxter.world's mirroring/1 (plugins/fem/README.md,
# "The lid on its mechanism"). The rigid arm and the 2 mm step stay as mirroring.yaml has them.
#   pipe run pipelines/mirroring-lid-mechanism.yaml
pipeline: mirroring-lid-mechanism
extends: mirroring.yaml
stages:
  primitive_forces:
    in: {world: world.world}
    with: {base: lid_mechanism, bottle: mirroring/1}
