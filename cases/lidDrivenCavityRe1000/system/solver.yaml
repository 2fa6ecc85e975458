ppe:
  tolerance: 1.0e-6
  maxIterations: 2000
shifting:
  enabled: true
  A: 2.0
referenceVelocity: 100
steadyStateTolerance: 1.0e-5   # relative kinetic-energy change over one write interval (1e-4 stopped runs at t = 39-40, with the deviation still falling)
