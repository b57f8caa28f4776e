# The next-action distribution after every prefix of a corpus, for compare_stolcke.py to run as a
# user would: `pipe run bench/grammar/predict_corpus.yaml --set corpus.path=sentences.txt`.
pipeline: predict_corpus
stages:
  grammar:
    use: grammar.load
    with: {path: ../../../shared/data/openbottle/grammar/earley_parser_input.txt, format: pcfg}
  corpus:
    use: grammar.read_corpus
    with: {path: sentences.txt, format: text}
  predict:
    use: grammar.predict_corpus
    in: {grammar: grammar.grammar, corpus: corpus.corpus}
