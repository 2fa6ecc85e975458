# Lid-driven cavity, Re = 3200: ISPH with particle shifting, to t = 100 L/U.
application: isph
dimension: 2
startTime: 0
endTime: 100
cfl: 0.1           # at 0.2 the downstream lid corner blows up within 30 steps at t = 36.8 (docs/results/firstOrderSuspects.md)
writeInterval: 5
writeFields: [velocity, pressure, shift]
checkpoint: {interval: 5}   # a run stopped by the health guard can go on from the last one (--restart)
