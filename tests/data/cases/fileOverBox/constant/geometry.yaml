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
  - name: probes
    type: file
    file: probes.csv
    marker: wall
markers:
  wall:
    type: wall
