# matrix: axes over parameters (labels mapped to values, or values that are their own labels) and
# over an input, an ids: pattern, one-value inputs paired by label, list inputs taking every
# element, and a seed axis (docs/graph-files.md).
pipeline: fuzz
seed: 3
stages:
  a:
    use: fuzz.source
    matrix: {scale: {small: 0.5, big: 2}, mode: [fast, exact]}
    ids: "src_{scale}_{mode}"
  b:
    use: fuzz.sink
    in: {x: src_small_fast.matrix, any: [a.table]}
    matrix: {count: {one: 1, two: 2}}
  c:
    use: fuzz.sink
    in: {x: b.y, any: []}
    matrix: {count: {one: 5, two: 6}}
  d:
    use: fuzz.sink
    in: {any: [c.y, a.matrix]}
    with: {count: 7}
    matrix: {x: {first: src_small_fast.matrix, second: src_big_exact.matrix}}
  e: {use: fuzz.source, matrix: {seed: [1, 2]}}
