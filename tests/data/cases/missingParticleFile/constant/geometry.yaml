spacing: 0.1
domain:
  min: [0, 0]
  max: [1, 1]
regions:
  - name: cloud
    type: file
    file: nowhere.csv
    marker: fluid
markers:
  wall:
    type: wall
