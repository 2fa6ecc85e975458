spacing: 0.1
domain:
  min: [0, 0]
  max: [1, 1]
regions:
  - {name: walls, type: box, min: [-0.2, -0.2], max: [1.2, 1.2], layers: 2, marker: wall}
  - name: water
    type: box
    min: [0, 0]
    max: [1, 1]
    marker: fluid
markers:
  wall:
    type: wall
