# Fluid: 12 x 12 x 12 particles in [0, 1]^3 (dx = 1/12), periodic along x. Walls: three layers around the duct
# in y and z (the box faces y = 0, 1 and z = 0, 1), filled as a box and repainted by the fluid.
spacing: 0.08333333333333333
domain:
  min: [0, 0, 0]
  max: [1, 1, 1]
  periodic: [true, false, false]
regions:
  - {name: walls, type: box, min: [0, -0.25, -0.25], max: [1, 1.25, 1.25], marker: wall}
  - {name: fluid, type: box, min: [0, 0, 0], max: [1, 1, 1], marker: fluid}
markers:
  wall: {type: wall}
