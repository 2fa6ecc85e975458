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
  - {name: bowtie, type: polygon, vertices: [[0.2, 0.2], [0.8, 0.8], [0.8, 0.2], [0.2, 0.8]], layers: 3, fluid: outside, marker: wall}
markers:
  wall:
    type: wall
