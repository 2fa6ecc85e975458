spacing: 0.0833333333333333
domain: {min: [0, 0, 0], max: [1, 1.25, 1]}
regions:
  - {name: floor, type: box, min: [-0.25, -0.25, -0.25], max: [1.25, 0, 1.25], marker: wall}
  - {name: x0, type: box, min: [-0.25, 0, -0.25], max: [0, 1.25, 1.25], marker: wall}
  - {name: x1, type: box, min: [1, 0, -0.25], max: [1.25, 1.25, 1.25], marker: wall}
  - {name: z0, type: box, min: [0, 0, -0.25], max: [1, 1.25, 0], marker: wall}
  - {name: z1, type: box, min: [0, 0, 1], max: [1, 1.25, 1.25], marker: wall}
  - {name: water, type: box, min: [0, 0, 0], max: [1, 1, 1], marker: fluid}
markers:
  wall: {type: wall}
