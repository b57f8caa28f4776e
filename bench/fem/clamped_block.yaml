# The clamped block of bench_clamped_block.cpp as a pipeline, for compare_fenicsx.py to run as a
# user would: `pipe run bench/fem/clamped_block.yaml --set load.path=fem-block/block_80k`.
# Bottom face (z = 0) fixed, top face (z = 0.06 m) moved 6 mm down and held laterally, one load
# step, E = 1 MPa, nu = 0.35, no gravity, Newton to a residual of 1e-10 of the force scale.
pipeline: clamped_block
stages:
  load:
    use: fem.load_tetmesh
    with: {path: block}
  solve:
    use: fem.solve
    in: {mesh: load.mesh}
    with:
      young_modulus: 1.0e6
      poisson_ratio: 0.35
      relative_tolerance: 1.0e-10
      boundary:
        base: {plane: [0, 0, 1, 0], displacement: [0, 0, 0]}
        top: {plane: [0, 0, 1, 0.06], displacement: [0, 0, -0.006]}
