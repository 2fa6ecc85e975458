# The downstream lid corner of the Re = 10 000 cavity (cases/lidDrivenCavityRe3200 with nu = 1, 100 x 100, dx = 1)
# at t = 17.8604, where it blew up: the fluid particles with x, y > 76.3 of that state (constant/corner.csv), moved
# to [0, 24]^2 and closed by walls on all sides, the top one a lid. The particle at (22.88, 22.94) is the one nearest
# the corner; the wall particles of the corner cell mirror to (23.5, 23.5), outside the hull of the fluid there.
spacing: 1.0
domain:
  min: [0, 0]
  max: [24, 24]
regions:
  - {name: walls, type: box, min: [-3.0, -3.0], max: [27.0, 27.0], layers: 3, marker: wall}
  - {name: lid, type: box, min: [-3.0, 24], max: [27.0, 27.0], marker: lid}
  - {name: fluid, type: file, file: constant/corner.csv, marker: fluid}
markers:
  wall: {type: wall, value: [0, 0]}
  lid: {type: lid, value: [100, 0]}
