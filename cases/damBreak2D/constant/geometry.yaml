# a / dx = 50: the column holds 50 x 100 = 5000 particles. Walls 3 layers (>= one support radius 2.6 dx) on the
# left, right and floor, up to the tank's top at 3a; the top is open (the domain box ends there).
spacing: 0.001143
domain:
  min: [0, 0]
  max: [0.2286, 0.17145]
regions:
  - {name: floor, type: box, min: [-0.003429, -0.003429], max: [0.232029, 0], marker: wall}
  - {name: left, type: box, min: [-0.003429, 0], max: [0, 0.17145], marker: wall}
  - {name: right, type: box, min: [0.2286, 0], max: [0.232029, 0.17145], marker: wall}
  - {name: column, type: box, min: [0, 0], max: [0.05715, 0.1143], marker: fluid}
markers:
  wall: {type: wall}
