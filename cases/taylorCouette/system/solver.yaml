ppe:
  tolerance: 1.0e-6
shifting:
  enabled: true
  A: 2.0
  maxShift: 0.1
steadyStateTolerance: 1.0e-6
