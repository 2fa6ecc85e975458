# Fluid 40 x 40 particles at dx = H/40 in [0, 1]^2; walls 3 layers (>= one support radius 2.6 dx) on the left,
# right and bottom, up to y = 1.2; the top is open (the domain box reaches y = 1.2).
spacing: 0.025
domain:
  min: [0, 0]
  max: [1, 1.2]
regions:
  - {name: floor, type: box, min: [-0.075, -0.075], max: [1.075, 0], marker: wall}
  - {name: left, type: box, min: [-0.075, 0], max: [0, 1.2], marker: wall}
  - {name: right, type: box, min: [1, 0], max: [1.075, 1.2], marker: wall}
  - {name: water, type: box, min: [0, 0], max: [1, 1], marker: fluid}
markers:
  wall: {type: wall}
