spacing: 0.1
domain:
  min: [0, 0]
  max: [1, 1]
regions:
  - name: water
    type: box
    min: [0, 0]
    max: [1, 1]
    marker: fluid
  - {name: post, type: circle, centre: [0.5, 0.5], radius: 0, layers: 3, fluid: outside, marker: wall}
markers:
  wall:
    type: wall
