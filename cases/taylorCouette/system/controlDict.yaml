# Taylor-Couette flow: the inner cylinder (R1 = 1) turns at omega = 1, the outer one (R2 = 2) is fixed; Re = 10.
application: isph
dimension: 2
startTime: 0
endTime: 10        # about one viscous time (R2 - R1)^2 / nu: the slowest transient has decayed by e^-10
cfl: 0.2
writeInterval: 1
writeFields: [velocity, pressure, marker]
