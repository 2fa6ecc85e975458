ppe:
  tolerance: 1.0e-6
shifting:
  enabled: true
referenceVelocity: 0.7367   # the analytic centreline velocity: deviations are divided by it
steadyStateTolerance: 1.0e-6
