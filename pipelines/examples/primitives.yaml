# The robot's ten primitives simulated on the bottle-1 lid (mirroring paper, section 3.3): the lid
# is tetrahedralized with TetGen, then a Robotiq 2F-85 parallel gripper grasps it from above and
# each primitive (move +-x, +-y, +-z, rotate cw/ccw about the tool axis, open, close) is marched
# quasi-statically with frictional level-set contact. The output holds F_m^sim, the force at each
# vertex of the lid's surface (the vertex set glove.project_forces uses), and the artifact
# directory of `primitives` gets one per-vertex force plot (SVG) per primitive.
#
#   pipe run pipelines/examples/primitives.yaml
#
# A different simulator producing PrimitiveForces can replace the `primitives` stage.
pipeline: primitives
seed: 1
stages:
  bottle:
    use: glove.bottle_mesh
    with: {bottle: bottle1, bottles: ../../data/openbottle/bottles.yaml, segments: 32}
  lid_volume:
    use: fem.tetrahedralize
    in: {surface: bottle.lid}
    with: {max_volume: 5.0e-8, preserve_surface: true}
  primitives:
    use: fem.simulate_primitives
    in: {mesh: lid_volume.mesh, surface: bottle.lid}
    with:
      robot: ../../data/robots/baxter.yaml
      young_modulus: 2.0e+7
      poisson_ratio: 0.4
      friction: 0.5
      translation_step: 0.002
      rotation_step: 0.1
      gripper_step: 0.0003
      steps: 2
