# The state-discontinuity repair of the mirroring paper (section 3.3, eq. 11) exercised end to end:
# the T-AOG is induced by the ADIOS-style learner (adios_style: ADIOS's candidates chosen by the eq. 6
# posterior gain; ADIOS as published has no such prior) under a stronger simplicity prior than the default
# (alpha 2, eq. 6's weight on the grammar's size, against grammar.induce's 0.5), so that its
# equivalence classes put units of different object states in one slot; 40 parse trees are
# sampled from it, and the plan takes the first in which a hoi unit's post-state differs from the
# next unit's pre-state (baxter.mirror_plan first_with_jump). The planner bridges the jump with
# inserted units (origin "repair:state" in plan/kl_table.csv) before the execution on the paper's
# three bottles. The trajectory baseline and Table 1 of the parent are dropped.
# Why alpha 2: at 0.5 whether any class mixes states depends on the corpus (with 6 or 8 simulated
# demonstrations none of 40 trees jumps); at 2 on every corpus tried (6, 8, 10, 12
# demonstrations) 10-28 of the 40 trees jump. The value serves the example's purpose, exercising
# the repair; it is not a claim about the best prior.
#
#   pipe run pipelines/examples/mirroring-repair.yaml
extends: ../mirroring.yaml
pipeline: mirroring-repair
stages:
  grammar: {with: {learner: adios_style, alpha: 2}}
  sample: {with: {count: 40}}
  plan: {with: {first_with_jump: true}}
  wrist: ~
  baseline_path: ~
  baseline_bottle: ~
  table1: ~
