density: 1
viscosity: 0.01        # Re = sqrt(g H) H / nu = 100
bodyForce: [0, -1, 0]
fields:
  pressure: {expression: "1 - y"}   # hydrostatic, rho g (H - y)
