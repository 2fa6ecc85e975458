# Lid-driven cavity, Re = re1000: ISPH with particle shifting, run towards steady state.
application: isph
dimension: 2
startTime: 0
endTime: 50
cfl: 0.2
writeInterval: 1
writeFields: [velocity, pressure, shift]
checkpoint: {interval: 5}   # a run stopped by the health guard can go on from the last one (--restart)
