# The velocity and pressure at every particle against the exact decaying vortex (postProcessing/deviation.md).
analytic:
  - {name: velocity, field: velocity, expression: ["-cos(2*pi*x)*sin(2*pi*y)*exp(-8*pi^2*0.01*t)", "sin(2*pi*x)*cos(2*pi*y)*exp(-8*pi^2*0.01*t)"]}
  - {name: pressure, field: pressure, zeroMean: true, expression: "-0.25*(cos(4*pi*x)+cos(4*pi*y))*exp(-16*pi^2*0.01*t)"}
