density: 1000
viscosity: 1.0e-6       # water
bodyForce: [0, -9.81]
fields:
  pressure: {expression: "1000 * 9.81 * (0.1143 - y)"}   # hydrostatic in the column at rest
