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
markers:
  wall:
    type: wall
