# Induce a T-AOG from the 65 OpenBottle demonstrations, draw it, and ask it what comes next.
#   pipe run pipelines/examples/grammar.yaml
# The grammar is exported as DOT and rendered as SVG into the run's artifact directories; the
# next-action distribution after the prefix is printed in the log of `next` and saved as JSON.
pipeline: grammar
seed: 1
stages:
  corpus:
    use: grammar.read_corpus
    with:
      path: $data/openbottle/grammar/sentences.txt
      mapping: $data/openbottle/grammar/annotation_mapping.txt
  induce:
    use: grammar.induce
    in: {corpus: corpus.corpus}
  dot:
    use: grammar.export
    with: {format: dot}
    in: {grammar: induce.grammar}
  svg:
    use: grammar.export
    with: {format: svg}
    in: {grammar: induce.grammar}
  next:
    use: grammar.predict_next
    with: {prefix: "approach grasp_right twist"}
    in: {grammar: induce.grammar}
  evaluate:
    use: grammar.evaluate
    in: {grammar: induce.grammar, corpus: corpus.corpus}
