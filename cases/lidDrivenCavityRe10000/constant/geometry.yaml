# Fluid: 100x100 particles at dx = 1.0 in [0, 100]^2. Walls: 3 layers (>= one support radius 2.6 dx) around it;
# later regions paint over earlier ones, so the frame is filled as wall, its top strip repainted as lid, and
# the inside repainted as fluid.
spacing: 1.0
domain:
  min: [0, 0]
  max: [100, 100]
regions:
  - {name: walls, type: box, min: [-3.0, -3.0], max: [103.0, 103.0], marker: wall}
  - {name: lid, type: box, min: [-3.0, 100], max: [103.0, 103.0], marker: lid}
  - {name: fluid, type: box, min: [0, 0], max: [100, 100], marker: fluid}
markers:
  wall: {type: wall, value: [0, 0]}
  lid: {type: lid, value: [100, 0]}
