# Martin & Moyce's (1952) dam break: a water column a = 57.15 mm wide and 2a high against the left wall of a tank
# 4a long and 3a high, released at t = 0 under gravity. SI units. endTime 0.2698 s is T = t sqrt(2 g / a) = 5, through
# the impact on the far wall (at a / dx = 50 the run is stopped at T = 6.7: see the README).
application: isph
dimension: 2
startTime: 0
endTime: 0.2698
cfl: 0.2
writeInterval: 0.02
checkpoint: {interval: 0.2}
