hOverDx: 1.3
laplacian: FULL_INVERSE2
operators:
  - output: lapF
    model: FULL_INVERSE2
    kind: laplacian
    input: f
