analytic:
  - {name: phi_error, field: phi, expression: sin(pi*x)*cos(pi*y/2)+x*y^2}
