# Tables I-III with 100 trials a bottle instead of the paper's scale of about 20 (its rates are
# counts of 17-23 trials), so that a difference of a few points between planners is not lost in
# the sampling noise of 100 trials a method (a 95 % interval about +-9 points wide). The
# networks and the grammar are the base graph's, and come from its cache.
#   pipe run pipelines/compatibility-more-trials.yaml
pipeline: compatibility-more-trials
extends: compatibility.yaml
stages:
  td: {with: {trials: 100}}
  bu: {with: {trials: 100}}
  both: {with: {trials: 100}}
