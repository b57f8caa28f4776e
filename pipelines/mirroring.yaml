# Force-based mirroring (Liu et al., "Mirroring without Overimitation", AAAI 2019), end to end on
# the embedded simulated demonstrator:
#
#   demonstrations (raw glove + Vicon files) -> calibrated forces and hand poses -> forces on the
#   bottle-1 lid -> K-means force types (N = 21) and segments -> object states -> Q-learning of
#   force/state associations -> hoi units -> T-AOG induction -> a sampled parse tree -> FEM force
#   responses of the robot's ten primitives -> KL mirroring plan -> execution on the paper's three
#   bottles against the trajectory-only baseline (Table 1).
#
#   pipe run pipelines/mirroring.yaml
#
# The run directory gets report.html with the figures of the paper's sections 4.2-4.4. Variants
# extend this file: mirroring-baseline.yaml, mirroring-value-iteration.yaml. To feed your own
# recordings, replace `simulate` by a stage (or a path) giving the same raw files: the readers
# below take a directory of <id>.glove.csv/.json and <id>.vicon.csv files.
pipeline: mirroring
seed: 7
stages:
  # --- Demonstrations: the human opens the push-to-open bottle 1 ---------------------------------
  simulate:
    use: glove.simulate
    with:
      bottles: [bottle1]
      trials: 8
      hand: ../data/openbottle/glove/hand.yaml
      calibration: ../data/openbottle/glove/calibration.yaml
      bottles_file: ../data/openbottle/bottles.yaml
  glove: {use: glove.read_stream, in: {directory: simulate.directory}}
  vicon: {use: mocap.read_vicon, in: {directory: simulate.directory}, with: {max_gap: 0.1}}
  align: {use: mocap.align, in: {glove: glove.streams, mocap: vicon.recordings}}
  forces:
    use: glove.calibrate
    in: {streams: glove.streams}
    with: {calibration: ../data/openbottle/glove/calibration.yaml, law: exponential}
  poses:
    use: glove.hand_pose
    in: {streams: glove.streams}
    with: {hand: ../data/openbottle/glove/hand.yaml, calibration_frames: 5}
  mesh:
    use: glove.bottle_mesh
    with: {bottle: bottle1, bottles: ../data/openbottle/bottles.yaml}

  # --- Section 3.1: forces on the object, force types, states, hoi units --------------------------
  project:
    use: glove.project_forces
    in: {forces: forces.forces, poses: poses.poses, demonstrations: align.demonstrations, mesh: mesh.lid}
  lid_state:
    use: mocap.object_state
    in: {demonstrations: align.demonstrations}
    with: {segments: frame, normalise: false}
  plot: {use: glove.plot, in: {forces: project.vertex_forces, states: lid_state.states}}
  clustering:
    use: cluster.kmeans
    in: {forces: project.vertex_forces}
    with: {clusters: 21, restarts: 10}
  force_types:
    use: cluster.force_types
    in: {forces: project.vertex_forces, clustering: clustering.clustering}
    with: {min_segment_frames: 3}
  # States in metres and radians from each demonstration's start (quarter turns, 5 mm of rise; the
  # lid is off 1 cm up); each force type is credited with the change while it acts.
  problem:
    use: qlearn.build_problem
    in: {force_types: force_types.force_types, states: lid_state.states}
    with: {distance_bins: 5, angle_bins: 5, distance_step: 0.005, angle_step: 1.5707963267948966, goal_distance: 0.01}
  learning:
    use: qlearn.q_learning
    in: {problem: problem.problem}
    with: {episodes: 2000, discount: 0.99, evaluate_every: 10}
  # Units that keep the state are kept too: grasping and pressing change no state, yet they are
  # the hidden forces the robot must reproduce.
  hoi:
    use: qlearn.hoi_units
    in: {problem: problem.problem, q_table: learning.q_table}
    with: {keep_unchanged: true}

  # --- Section 3.2: the T-AOG and a parse tree sampled from it -------------------------------------
  corpus: {use: grammar.corpus_from_hoi, in: {hoi: hoi.hoi}}
  grammar: {use: grammar.induce, in: {corpus: corpus.corpus}}
  grammar_drawing: {use: grammar.export, in: {grammar: grammar.grammar}, with: {format: svg}}
  sample: {use: grammar.sample, in: {grammar: grammar.grammar}, with: {count: 1}}
  parse_tree: {use: grammar.hoi_from_sentences, in: {sentences: sample.sentences, hoi: hoi.hoi}}

  # --- Section 3.3: the robot's primitives simulated with FEM, and the mirroring plan --------------
  lid_volume:
    use: fem.tetrahedralize
    in: {surface: mesh.lid}
    with: {max_volume: 5.0e-8, preserve_surface: true}
  # The paper's primitives are changes of the end-effector pose (Sec. 3.3), simulated as such: the
  # gripper is moved, not pushed through a compliant arm (arm_stiffness 0), by the 2 mm step this
  # pipeline has always used (no source). With the fem plugin's default, the Baxter arm's 450 N/m
  # in series, a translation adds a few newtons to a grasp of about 150 N a pad, every force field
  # looks like the grasp, and eq. 8 picks closing the gripper (a10) for every unit: M opens
  # 0 / 0 / 96.2 % (issue 16; plugins/fem/README.md). The lid on its lock's spring instead of
  # clamped (base: lid_mechanism, mirroring-lid-mechanism.yaml) gives the recorded few newtons
  # with this rigid arm too, but the lid then follows the pads' grip, the palm never presses, and
  # eq. 8 picks a10 for every unit (plugins/fem/README.md). The turns start from the press and hold it,
  # as the original robot's twist follows its push with no neutral between and its wrist's Fz stays
  # at the push's level through the twist (robot/*.csv; plugins/fem/README.md).
  primitive_forces:
    use: fem.simulate_primitives
    in: {mesh: lid_volume.mesh, surface: mesh.lid}
    with: {robot: ../data/robots/baxter.yaml, young_modulus: 2.0e+7, poisson_ratio: 0.4, friction: 0.5, steps: 2,
           arm_stiffness: 0, translation_step: 0.002, turns_from_press: true}
  # The robot turns as the simulation does: each a7/a8 presses the held lid 1 cm (the original's
  # push), turns, and lifts the press, so a re-grasp at the wrist's joint limit is pressed again.
  robot: {use: baxter.primitives, with: {robot_file: ../data/robots/baxter.yaml, turns_from_press: true}}
  # Eq. 8 decides (the planner's default): the least KL divergence, the unit's state change
  # breaking only ties within the largest KL gap of two mirrored primitives (plugins/baxter/README.md).
  plan:
    use: baxter.mirror_plan
    in:
      parse: parse_tree.parse
      primitive_forces: primitive_forces.forces
      robot: robot.robot
      corpus: hoi.hoi
      vertex_forces: project.vertex_forces

  # --- Section 4.4: execution on the paper's three bottles, against the baseline -------------------
  world: {use: baxter.world}
  # mirror_bottle1 .. 3, baseline_path1 .. 3 and baseline_bottle1 .. 3 (an element's id seeds its
  # trials); each baseline_bottleN executes baseline_pathN's trajectory, paired by the bottle axis.
  mirror_bottle:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world, plan: plan.plan}
    with: {trials: 26}
    matrix: &bottles {bottle: {"1": mirroring/1, "2": mirroring/2, "3": mirroring/3}}
    ids: "mirror_bottle{bottle}"
  wrist: {use: mocap.wrist_trajectory, in: {demonstrations: align.demonstrations, hands: poses.poses}}
  baseline_path:
    use: baxter.trajectory_baseline
    in: {robot: robot.robot, world: world.world, wrist: wrist.trajectory}
    matrix: *bottles
    ids: "baseline_path{bottle}"
  baseline_bottle:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world, trajectory: baseline_path.trajectory}
    with: {method: trajectory, trials: 26}
    matrix: *bottles
    ids: "baseline_bottle{bottle}"
  table1:
    use: baxter.evaluate
    in:
      trials: [baseline_bottle.trials, mirror_bottle.trials]
      world: world.world
