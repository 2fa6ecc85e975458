# The test function and its exact derivatives, for comparison in ParaView.
fields:
  phi:
    expression: sin(pi*x)*sin(pi*y)
  grad_exact:
    expression: [pi*cos(pi*x)*sin(pi*y), pi*sin(pi*x)*cos(pi*y)]
  lap_exact:
    expression: -2*pi^2*sin(pi*x)*sin(pi*y)
  anisotropic_exact:
    expression: -1.2*pi^2*sin(pi*x)*sin(pi*y) - 0.8*pi^2*cos(pi*x)*cos(pi*y)
