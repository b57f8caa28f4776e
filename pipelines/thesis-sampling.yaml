# The thesis's baseline (section 7, Table 7.1): the robot executes action sequences sampled from
# the T-AOG, tabulated in the thesis's five classes (extra and wrong actions apart). The same
# executions as Table I of the compatibility paper (compatibility-topdown.yaml), which the thesis
# evaluated on about 20 trials a bottle; the networks are not trained.
#   pipe run pipelines/thesis-sampling.yaml
pipeline: thesis-sampling
extends: compatibility-topdown.yaml
stages:
  td: {with: {label: sampling}}
