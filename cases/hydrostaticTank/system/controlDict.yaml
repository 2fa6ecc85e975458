# Still water in a tank open at the top, depth H = 1, width 1, g = 1, rho = 1 (units of H, sqrt(H/g), rho g H).
application: isph
dimension: 2
startTime: 0
endTime: 20          # t sqrt(g/H)
cfl: 0.2
writeInterval: 1
