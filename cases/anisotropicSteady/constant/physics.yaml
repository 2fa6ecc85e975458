# K = R(theta) diag(1, 1e-3) R(theta)^T with theta = pi/6 + x y: the fast direction turns by up to 57 degrees across
# the disk. phi = sin(pi x) cos(pi y / 2) + x y^2; the source s = -div(K grad phi) was derived symbolically (sympy).
diffusivity:
  xx: 0.001 + 0.999*cos(pi/6 + x*y)^2
  yy: 0.001 + 0.999*sin(pi/6 + x*y)^2
  xy: 0.999*sin(pi/6 + x*y)*cos(pi/6 + x*y)
source: -999*x^2*y*sin(x*y + pi/6)*cos(x*y + pi/6)/250 + 2997*x*y^2*sin(x*y + pi/6)^2/1000 - 2997*x*y^2*cos(x*y + pi/6)^2/1000 + 999*pi*x*sin(pi*x)*sin(pi*y/2)*sin(x*y + pi/6)*cos(x*y + pi/6)/1000 + 999*pi*x*sin(x*y + pi/6)^2*cos(pi*x)*cos(pi*y/2)/1000 - 999*x*sin(x*y + pi/6)^2/500 - 999*pi*x*cos(pi*x)*cos(pi*y/2)*cos(x*y + pi/6)^2/1000 - x/500 + 999*y^3*sin(x*y + pi/6)*cos(x*y + pi/6)/500 - 999*pi*y*sin(pi*x)*sin(pi*y/2)*sin(x*y + pi/6)^2/2000 + 999*pi*y*sin(pi*x)*sin(pi*y/2)*cos(x*y + pi/6)^2/2000 + 999*pi*y*sin(x*y + pi/6)*cos(pi*x)*cos(pi*y/2)*cos(x*y + pi/6)/500 - 999*y*sin(x*y + pi/6)*cos(x*y + pi/6)/250 + 999*pi^2*sin(pi*x)*sin(x*y + pi/6)^2*cos(pi*y/2)/4000 + 999*pi^2*sin(pi*x)*cos(pi*y/2)*cos(x*y + pi/6)^2/1000 + pi^2*sin(pi*x)*cos(pi*y/2)/800 + 999*pi^2*sin(pi*y/2)*sin(x*y + pi/6)*cos(pi*x)*cos(x*y + pi/6)/1000
fields:
  phi: {expression: "0"}
  exact: {expression: sin(pi*x)*cos(pi*y/2)+x*y^2}
boundaryConditions:
  edge: {type: dirichlet, value: sin(pi*x)*cos(pi*y/2)+x*y^2}
