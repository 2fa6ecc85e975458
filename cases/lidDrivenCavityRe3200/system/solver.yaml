ppe:
  tolerance: 1.0e-2   # relative PPE residual: a tighter one does not change the centreline deviations at t = 50 and costs more iterations (docs/results/performance.md)
  maxIterations: 2000
  warmStart: average  # mean of the last two pressures, which alternate at theta < 1: the fewest iterations here (docs/results/performance.md)
  solver: gmres       # fewer products with the matrix than BiCGSTAB at this loose tolerance (docs/results/performance.md)
shifting:
  enabled: true
  A: 1.0             # the shift per unit time A h U, whose diffusion damps the vortex: u / v RMS 0.0182 / 0.0223 U at t = 100 against 0.0205 / 0.0242 with A = 2 (README)
  maxShift: 0.2       # dx per step
  speed: reference    # D = A h U dt: the slow particles at the upstream lid corner are shifted too (with their own speed the corner empties and the run stops at t = 7.4)
  limiter: bounded    # the corrected velocity within the range of the data around the particle: at the lid corners grad u is singular
referenceVelocity: 100          # U: the time step before the flow develops, and the shift's speed
steadyStateTolerance: 1.0e-5   # relative kinetic-energy change over one write interval; a looser one stops while the deviation still falls
projectionTheta: 0.6           # theta projection: less numerical damping than the classical theta = 1 (IsphSolver.hpp; docs/results/stability.md)
