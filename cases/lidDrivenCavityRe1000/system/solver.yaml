ppe:
  tolerance: 1.0e-2   # relative PPE residual; at h/dx 1.2, 1e-4 and 1e-2 gave the same deviations at t = 50 (0.0087/0.0144 U) with 32 and 12 iterations per step (docs/results/performance.md, round 5)
  maxIterations: 2000
  solver: gmres       # 16.7 products with A per step against BiCGSTAB's 14.3 iterations (28.5 products), 0.71-0.91 of its PPE time; preconditioner: twoLevel took 12.0 but two of three runs stopped at the downstream lid corner (docs/results/performance.md, round 6)
shifting:
  enabled: true
  A: 2.0
referenceVelocity: 100
steadyStateTolerance: 1.0e-5   # relative kinetic-energy change over one write interval (1e-4 stopped runs at t = 39-40, with the deviation still falling)
