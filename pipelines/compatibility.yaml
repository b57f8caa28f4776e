# Neural compatibility (Edmonds et al., "Feeling the Force", IROS 2017, and the thesis behind it),
# end to end on the original authors' recordings:
#
#   the 65 segmented human demonstrations -> T-AOG induced from them -> Earley prefix
#   probabilities as the top-down term; the glove windows -> tactile autoencoder (fluent
#   embedding) -> bottom-up next-action planner; the Baxter's successful executions -> embodiment
#   mapping robot -> human embedding; the bottom-up term -> the robot planner choosing each next
#   action by argmin E_top-down + E_bottom-up (eq. 2-5) -> execution on the simulated bottles 1-5
#   -> Tables I-III (top-down only, bottom-up only, combined).
#
#   pipe run pipelines/compatibility.yaml
#
# Variants: compatibility-topdown.yaml, compatibility-bottomup.yaml, compatibility-online.yaml.
pipeline: compatibility
seed: 1
stages:
  # --- Top-down: the grammar of the demonstrations (section IV-B) ---------------------------------
  corpus:
    use: grammar.read_corpus
    with:
      path: $data/openbottle/grammar/sentences.txt
      mapping: $data/openbottle/grammar/annotation_mapping.txt
  # Two departures in the discrepancy search: Score_A -181.51 against -183.51 with one (grammar README).
  grammar: {use: grammar.induce, in: {corpus: corpus.corpus}, with: {discrepancies: 2}}
  grammar_drawing: {use: grammar.export, in: {grammar: grammar.grammar}, with: {format: svg}}
  # Leave-one-out held-out coverage and likelihood beside Score_A/B (the grammar's counts refitted
  # without the left-out sentence; `learner: tu` re-induces per fold, see the grammar README).
  grammar_scores: {use: grammar.evaluate, in: {grammar: grammar.grammar, corpus: corpus.corpus}, with: {folds: 65}}
  top_down: {use: grammar.top_down, in: {grammar: grammar.grammar}}

  # --- Bottom-up: the networks of section IV-C, trained on the real recordings ------------------
  windows: {use: glove.read_windows, with: {path: $data/openbottle/human}}
  robot_samples: {use: nn.read_robot, with: {directory: $data/openbottle/robot, pattern: success}}
  # Another day's executions (with failures), never trained on by the mapping the robot uses.
  robot_feb17: {use: nn.read_robot, with: {directory: $data/openbottle/robot_feb17, pattern: ""}}
  autoencoder:
    use: nn.train_autoencoder
    in: {windows: windows.windows}
    with: {embedding: 8, hidden: [64, 32], split_seed: 0}
  # joint: the autoencoder fine-tuned together with the planner, as the thesis (section 5.1) and
  # the original code train them; embodiment and bottom_up read the tuned one (planner.embedding).
  planner:
    use: nn.train_planner
    in: {windows: windows.windows, autoencoder: autoencoder.autoencoder}
    with: {split_seed: 0, joint: true}
  # The planner's held-out accuracy over all five folds of demonstrations (fold 0 is the one above,
  # whose networks the robot uses), beside logistic regression and the current-action baseline.
  # Written out pair by pair rather than as two matrices, which would list every autoencoder
  # before the planners: the run record and report keep the order they have always had.
  autoencoder_fold1: {use: nn.train_autoencoder, in: {windows: windows.windows}, with: {embedding: 8, hidden: [64, 32], split_seed: 0, test_fold: 1}}
  planner_fold1: {use: nn.train_planner, in: {windows: windows.windows, autoencoder: autoencoder_fold1.autoencoder}, with: {split_seed: 0, test_fold: 1, joint: true}}
  autoencoder_fold2: {use: nn.train_autoencoder, in: {windows: windows.windows}, with: {embedding: 8, hidden: [64, 32], split_seed: 0, test_fold: 2}}
  planner_fold2: {use: nn.train_planner, in: {windows: windows.windows, autoencoder: autoencoder_fold2.autoencoder}, with: {split_seed: 0, test_fold: 2, joint: true}}
  autoencoder_fold3: {use: nn.train_autoencoder, in: {windows: windows.windows}, with: {embedding: 8, hidden: [64, 32], split_seed: 0, test_fold: 3}}
  planner_fold3: {use: nn.train_planner, in: {windows: windows.windows, autoencoder: autoencoder_fold3.autoencoder}, with: {split_seed: 0, test_fold: 3, joint: true}}
  autoencoder_fold4: {use: nn.train_autoencoder, in: {windows: windows.windows}, with: {embedding: 8, hidden: [64, 32], split_seed: 0, test_fold: 4}}
  planner_fold4: {use: nn.train_planner, in: {windows: windows.windows, autoencoder: autoencoder_fold4.autoencoder}, with: {split_seed: 0, test_fold: 4, joint: true}}
  planner_folds:
    use: nn.fold_report
    in: {folds: [planner.metrics, planner_fold1.metrics, planner_fold2.metrics, planner_fold3.metrics, planner_fold4.metrics]}
  embodiment:
    use: nn.train_embodiment
    in: {windows: windows.windows, autoencoder: planner.embedding, planner: planner.planner, robot: robot_samples.samples, other_day: robot_feb17.samples}
    with: {hidden: [256], split_seed: 0}
  # The reverse transfer: a mapping trained on the February executions, tested on robot/ (report only).
  embodiment_feb17:
    use: nn.train_embodiment
    in: {windows: windows.windows, autoencoder: planner.embedding, planner: planner.planner, robot: robot_feb17.samples, other_day: robot_samples.samples}
    with: {hidden: [256], split_seed: 0}
  # Both directions on all five folds of executions (fold 0 is the stage above; one fold holds
  # 6 executions of robot/ or 2-3 of February, so a single fold's figures move by a few samples).
  embodiment_fold:
    use: nn.train_embodiment
    in: {windows: windows.windows, autoencoder: planner.embedding, planner: planner.planner, robot: robot_samples.samples, other_day: robot_feb17.samples}
    with: {hidden: [256], split_seed: 0}
    matrix: {test_fold: [1, 2, 3, 4]}
    ids: "embodiment_fold{test_fold}"
  embodiment_folds: {use: nn.fold_report, in: {folds: [embodiment.metrics, embodiment_fold.metrics]}}
  embodiment_feb17_fold:
    use: nn.train_embodiment
    in: {windows: windows.windows, autoencoder: planner.embedding, planner: planner.planner, robot: robot_feb17.samples, other_day: robot_samples.samples}
    with: {hidden: [256], split_seed: 0}
    matrix: {test_fold: [1, 2, 3, 4]}
    ids: "embodiment_feb17_fold{test_fold}"
  embodiment_feb17_folds: {use: nn.fold_report, in: {folds: [embodiment_feb17.metrics, embodiment_feb17_fold.metrics]}}
  # The February executions through the networks the robot uses (trained on robot/ only): mapped
  # embeddings, next-action distributions and their accuracy, calibrated by robot/'s resting wrench.
  feb17_applied:
    use: nn.apply
    in: {mapping: embodiment.mapping, planner: planner.planner, robot: robot_feb17.samples, reference: robot_samples.samples}
  bottom_up: {use: nn.bottom_up, in: {planner: planner.planner, mapping: embodiment.mapping}}

  # --- The robot: plan each next action and execute it in the simulated bottle world (section V) --
  robot: {use: baxter.primitives, with: {robot_file: ../data/robots/baxter.yaml}}
  world: {use: baxter.world}
  # The real executions' wrist per bottle and action, drawn behind each trial's (AAAI'19 Fig. 9).
  recorded: {use: baxter.recorded_wrench, in: {robot: robot.robot}, with: {days: [$data/openbottle/robot, $data/openbottle/robot_feb17]}}
  # One execution stage a method and bottle: td_1 .. td_5, bu_1 .. bu_5, both_1 .. both_5 (an
  # element's id seeds its trials). The methods differ in the terms they read.
  td:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term}
    with: {method: top_down, trials: 20}
    matrix: &bottles {bottle: {"1": compatibility/1, "2": compatibility/2, "3": compatibility/3, "4": compatibility/4, "5": compatibility/5}}
  bu:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world, recorded: recorded.stats, bottom_up: bottom_up.term}
    with: {method: bottom_up, trials: 20}
    matrix: *bottles
  both:
    use: baxter.execute
    in: {robot: robot.robot, world: world.world, recorded: recorded.stats, top_down: top_down.term, bottom_up: bottom_up.term}
    with: {method: combined, trials: 20}
    matrix: *bottles
  tables:
    use: baxter.evaluate
    in:
      trials: [td.trials, bu.trials, both.trials]  # 15 lists, bottles 1-5 of each method
      world: world.world
    with: {demonstrations: $data/openbottle/grammar}
