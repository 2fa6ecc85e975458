# Lid-driven cavity, Re = 10 000: ISPH with particle shifting, to t = 100 L/U.
application: isph
dimension: 2
startTime: 0
endTime: 100
cfl: 0.1           # as at Re = 3200: at 0.2 the shift (A h U dt = A cfl h^2) disorders the particles (docs/results/stability.md, section 16)
writeInterval: 5
writeFields: [velocity, pressure, shift]
checkpoint: {interval: 5}   # a run stopped by the health guard can go on from the last one (--restart)
