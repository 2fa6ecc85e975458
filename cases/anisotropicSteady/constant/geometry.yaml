# The unit disk in rings dx = 0.02 apart (about 7,900 particles), inside three rings of boundary particles holding
# the exact solution (Dirichlet).
spacing: 0.02
domain:
  min: [-1.1, -1.1]
  max: [1.1, 1.1]
regions:
  - {name: edge, type: circle, centre: [0, 0], radius: 1, layers: 3, fluid: inside, marker: edge}
  - {name: disk, type: circle, centre: [0, 0], radius: 1, marker: fluid}
markers:
  edge: {type: wall}
