# K = R_z(pi/4) diag(0.2, 1, 0.5) R_z^T; exact: phi = sqrt(det S0 / det S(t)) exp(-x^T S(t)^-1 x / 2), S(t) = S0 + 2 K t,
# S0 = 0.02 I.
diffusivity: {xx: 0.6, yy: 0.6, zz: 0.5, xy: -0.4, yz: 0, zx: 0}
fields:
  phi: {expression: sqrt(0.000008/(((0.02+1.2*t)^2-0.64*t^2)*(0.02+t)))*exp(-0.5*(((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2)+z^2/(0.02+t)))}
  exact: {expression: sqrt(0.000008/(((0.02+1.2*t)^2-0.64*t^2)*(0.02+t)))*exp(-0.5*(((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2)+z^2/(0.02+t)))}
boundaryConditions:
  edge: {type: dirichlet, value: sqrt(0.000008/(((0.02+1.2*t)^2-0.64*t^2)*(0.02+t)))*exp(-0.5*(((0.02+1.2*t)*(x^2+y^2)+1.6*t*x*y)/((0.02+1.2*t)^2-0.64*t^2)+z^2/(0.02+t)))}
