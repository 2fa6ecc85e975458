# The still tank of cases/hydrostaticTank in 3D: 12^3 water particles, walls on five sides above the water.
application: isph
dimension: 3
endTime: 1
cfl: 0.2
writeInterval: 1
