# Fluid: 16 x 16 x 16 particles in [0, 1]^3 (dx = 1/16), periodic along x. Walls: three layers around the duct
# in y and z (the box faces y = 0, 1 and z = 0, 1), filled as a box and repainted by the fluid.
spacing: 0.0625
domain:
  min: [0, 0, 0]
  max: [1, 1, 1]
  periodic: [true, false, false]
regions:
  - {name: walls, type: box, min: [0, -0.1875, -0.1875], max: [1, 1.1875, 1.1875], marker: wall}
  - {name: fluid, type: box, min: [0, 0, 0], max: [1, 1, 1], marker: fluid}
markers:
  wall: {type: wall}
