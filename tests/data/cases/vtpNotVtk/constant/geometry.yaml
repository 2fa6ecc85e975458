spacing: 0.1
domain:
  min: [0, 0]
  max: [1, 1]
regions:
  - name: cloud
    type: file
    file: particles.vtp
    marker: fluid
markers:
  wall:
    type: wall
