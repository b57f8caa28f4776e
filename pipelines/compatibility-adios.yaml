# The compatibility pipeline with the second grammar learner (ADIOS-style motif extraction and
# equivalence classes) in place of Tu et al.'s bicluster learner: one parameter of one stage.
#   pipe run pipelines/compatibility-adios.yaml
pipeline: compatibility-adios
extends: compatibility.yaml
stages:
  grammar: {with: {learner: adios}}
