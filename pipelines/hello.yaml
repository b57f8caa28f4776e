# The smallest pipeline: a seeded random matrix, scaled twice. Uses the example plugin of
# docs/writing-a-plugin.md (built in every build tree, not installed: an installed pipe finds it
# once built out of tree, through PIPE_PLUGIN_PATH, as the guide shows).
pipeline: hello
seed: 7
stages:
  draw:   {use: example.random_matrix, with: {rows: 4, cols: 3}}
  double: {use: example.scale, in: {x: draw.matrix}}
  halve:  {use: example.scale, with: {factor: 0.5}, in: {x: double.y}}
