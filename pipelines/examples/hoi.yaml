# From simulated demonstrations to hoi units and the grammar induced from them (mirroring paper,
# AAAI 2019, section 3.1-3.2): projected hand forces are clustered into 21 force types (eq. 2-3),
# the lid-bottle state is quantized per force segment into 25 states (eq. 4), Q-learning
# associates force types with state changes (eq. 5, Fig. 7), and every successful
# demonstration's hoi units form the corpus of the T-AOG.
#
#   pipe run pipelines/examples/hoi.yaml
#
# Swaps, one line each:
#   clustering:  use: cluster.minibatch_kmeans          (instead of cluster.kmeans)
#   learning:    use: qlearn.value_iteration            (exact, instead of qlearn.q_learning;
#                                                        drop the Q-learning parameters)
# Choosing N: add  select_k: {use: cluster.select_k, in: {forces: forces.forces}}  and look at
# the plots in its artifact directory.
pipeline: hoi
seed: 7
stages:
  demos:
    use: glove.simulate
    with: {count: 10}
  forces:
    use: glove.project_forces
    in: {demos: demos.demonstrations}
  clustering:
    use: cluster.kmeans
    in: {forces: forces.forces}
    with: {clusters: 21, restarts: 10}
  force_types:
    use: cluster.force_types
    in: {forces: forces.forces, clustering: clustering.clustering}
    with: {min_segment_frames: 3}
  states:
    use: mocap.object_state
    in: {demos: demos.demonstrations, force_types: force_types.force_types}
  problem:
    use: qlearn.build_problem
    in: {force_types: force_types.force_types, states: states.states}
    with: {distance_bins: 5, angle_bins: 5}
  learning:
    use: qlearn.q_learning
    in: {problem: problem.problem}
    with: {episodes: 2000, discount: 0.99, evaluate_every: 10}
  hoi:
    use: qlearn.hoi_units
    in: {problem: problem.problem, q_table: learning.q_table}
  corpus:
    use: grammar.corpus_from_hoi
    in: {hoi: hoi.hoi}
  grammar:
    use: grammar.induce
    in: {corpus: corpus.corpus}
