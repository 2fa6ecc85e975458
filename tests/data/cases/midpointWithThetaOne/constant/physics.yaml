density: 1
fields:
  f:
    expression: sin(pi*x)*cos(pi*y)
  u:
    expression: [y, -x]
