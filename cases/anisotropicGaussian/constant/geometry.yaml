# 80 x 80 disordered particles (eps = 0.2) on [-1, 1]^2, dx = 0.025, inside a frame of 3 regular layers (one
# support radius, 2.6 dx) that holds the exact solution (Dirichlet).
spacing: 0.025
domain:
  min: [-1.075, -1.075]
  max: [1.075, 1.075]
regions:
  - {name: frame, type: box, min: [-1.075, -1.075], max: [1.075, 1.075], marker: edge}
  - {name: fluid, type: box, min: [-1, -1], max: [1, 1], marker: fluid, disorder: {epsilon: 0.2, seed: 1}}
markers:
  edge: {type: wall}
