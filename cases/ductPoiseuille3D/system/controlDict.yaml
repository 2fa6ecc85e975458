# Body-force-driven flow in a square duct (side 1, walls on four sides, periodic along x), started from rest.
application: isph
dimension: 3
startTime: 0
endTime: 5         # the slowest transient decays as exp(-2 pi^2 nu t): e^-10 by t = 5
cfl: 0.2
writeInterval: 1
writeFields: [velocity, pressure]
