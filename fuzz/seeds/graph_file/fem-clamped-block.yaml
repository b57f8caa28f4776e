# The clamped-block benchmark case as a pipeline: a 0.02 x 0.02 x 0.06 m Neo-Hookean block
# (E = 1 MPa, nu = 0.35), bottom face fixed, top face moved 6 mm down in one load step. The
# reaction table's row `top` is the force on the top face (compare bench/fem).
#
#   pipe run pipelines/examples/fem-clamped-block.yaml
pipeline: fem-clamped-block
seed: 1
stages:
  box:
    use: fem.box
    with: {size: [0.02, 0.02, 0.06], divisions: [1, 1, 1]}
  block:
    use: fem.tetrahedralize
    in: {surface: box.surface}
    with: {max_volume: 2.6e-9, preserve_surface: false}
  solve:
    use: fem.solve
    in: {mesh: block.mesh}
    with:
      young_modulus: 1.0e+6
      poisson_ratio: 0.35
      boundary:
        bottom: {plane: [0, 0, 1, 0], displacement: [0, 0, 0]}
        top: {plane: [0, 0, 1, 0.06], displacement: [0, 0, -0.006]}
      relative_tolerance: 1.0e-10
