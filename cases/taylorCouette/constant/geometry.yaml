# Fluid: the annulus 1 < r < 2 in rings dx apart (20 across the gap). Walls: three rings inside r = 1 (the inner
# cylinder, an obstacle: fluid outside) and three outside r = 2 (the container: fluid inside). Each wall particle
# carries its closest point on its circle, through which it is mirrored into the fluid.
spacing: 0.05
domain:
  min: [-2, -2]
  max: [2, 2]
regions:
  - {name: innerWall, type: circle, centre: [0, 0], radius: 1, layers: 3, fluid: outside, marker: inner}
  - {name: outerWall, type: circle, centre: [0, 0], radius: 2, layers: 3, fluid: inside, marker: outer}
  - {name: fluid, type: annulus, centre: [0, 0], inner: 1, outer: 2, marker: fluid}
markers:
  inner: {type: wall, angularVelocity: 1, centre: [0, 0]}
  outer: {type: wall}
