# 32^3 disordered particles (eps = 0.2) on [-1, 1]^3, dx = 0.0625, inside a frame of 3 regular layers holding the
# exact solution (Dirichlet).
spacing: 0.0625
domain:
  min: [-1.1875, -1.1875, -1.1875]
  max: [1.1875, 1.1875, 1.1875]
regions:
  - {name: frame, type: box, min: [-1.1875, -1.1875, -1.1875], max: [1.1875, 1.1875, 1.1875], marker: edge}
  - {name: fluid, type: box, min: [-1, -1, -1], max: [1, 1, 1], marker: fluid, disorder: {epsilon: 0.2, seed: 1}}
markers:
  edge: {type: wall}
