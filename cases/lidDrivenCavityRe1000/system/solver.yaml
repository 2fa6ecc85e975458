ppe:
  tolerance: 1.0e-4   # relative PPE residual; 1e-5 and 1e-6 gave the same deviations to within 2 % at t = 25 (docs/results/performance.md, round 4) with 1.3x and 1.6x the iterations
  maxIterations: 2000
shifting:
  enabled: true
  A: 2.0
referenceVelocity: 100
steadyStateTolerance: 1.0e-5   # relative kinetic-energy change over one write interval (1e-4 stopped runs at t = 39-40, with the deviation still falling)
