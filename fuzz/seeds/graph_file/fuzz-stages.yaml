# Every kind of port and parameter of the target's fuzz.source and fuzz.sink stages.
pipeline: fuzz
seed: 3
stages:
  a: {use: fuzz.source, with: {rows: 5, scale: -2.5, mode: exact, flag: true}}
  b:
    use: fuzz.sink
    in: {x: a.matrix, table: a.table, any: [a.matrix, a.table]}
    with: {weights: [0.5, 3], names: [u, v], options: {k: 1, l: [2]}, count: 7}
  c: {use: fuzz.sink, in: {x: b.y, any: []}, with: {count: -1, file: graph.yaml}}
