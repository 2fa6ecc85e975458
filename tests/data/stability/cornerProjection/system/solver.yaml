ppe:
  tolerance: 1.0e-2
  warmStart: average
  solver: gmres
  monitorInterval: 1   # every step (the tests set it)
shifting:
  enabled: true
  A: 2.0
  maxShift: 0.2
  speed: reference
referenceVelocity: 100
projectionTheta: 0.6
