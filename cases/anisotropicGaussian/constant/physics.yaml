# K = R(pi/4) diag(0.2, 1) R(pi/4)^T. The exact solution: phi = sqrt(det S0 / det S(t)) exp(-x^T S(t)^-1 x / 2),
# S(t) = S0 + 2 K t, S0 = 0.02 I (a Gaussian of width 0.14 at t = 0).
diffusivity: {xx: 0.6, yy: 0.6, xy: -0.4}
fields:
  phi:
    expression: sqrt(0.0004/((0.02+1.2*t)^2-0.64*t^2))*exp(-0.5*((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2))
  exact:
    expression: sqrt(0.0004/((0.02+1.2*t)^2-0.64*t^2))*exp(-0.5*((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2))
boundaryConditions:
  edge:
    type: dirichlet
    value: sqrt(0.0004/((0.02+1.2*t)^2-0.64*t^2))*exp(-0.5*((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2))
