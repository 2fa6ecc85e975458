# Lid-driven cavity, Re = re1000: ISPH with particle shifting, run towards steady state.
application: isph
dimension: 2
startTime: 0
endTime: 50
cfl: 0.3   # with shifting.A cfl = 0.4: 11,674 steps to the steady state at t = 42, against 20,834 to t = 50 at 0.2, and a smaller deviation (docs/results/cavityTimeStep.md)
writeInterval: 1
writeFields: [velocity, pressure, shift]
checkpoint: {interval: 5}   # a run stopped by the health guard can go on from the last one (--restart)
