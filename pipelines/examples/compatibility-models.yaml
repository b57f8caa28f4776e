# The neural compatibility model of "Feeling the Force" (IROS 2017, section IV-C, Fig. 7),
# trained on the real OpenBottle recordings: the tactile autoencoder (fluent embedding), the
# bottom-up next-action planner and the robot-to-human embodiment mapping, then the bottom-up
# term the robot planner calls. Metrics, loss curves and the confusion matrix are outputs (and
# plots in each stage's artifact directory).
#
#   pipe run pipelines/examples/compatibility-models.yaml
#
# The three training stages share split_seed, so the planner is tested on windows the
# autoencoder never trained on. To use pretrained TorchScript networks instead, replace the
# three training stages by
#   networks: {use: nn.load, with: {directory: path/to/networks}}
# and connect networks.planner / networks.mapping below.
pipeline: compatibility-models
seed: 1
stages:
  windows:
    use: glove.read_windows
    with: {path: $data/openbottle/human}
  robot:
    use: nn.read_robot
    with: {directory: $data/openbottle/robot, pattern: success}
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
  embodiment:
    use: nn.train_embodiment
    in: {windows: windows.windows, autoencoder: planner.embedding, planner: planner.planner, robot: robot.samples}
    with: {hidden: [256], split_seed: 0}
  bottom_up:
    use: nn.bottom_up
    in: {planner: planner.planner, mapping: embodiment.mapping}
