ppe:
  tolerance: 1.0e-2   # relative PPE residual: a tighter one does not change the centreline deviations at t = 50 and costs more iterations (docs/results/performance.md)
  maxIterations: 2000
  warmStart: average  # mean of the last two pressures, which alternate at theta < 1: the fewest iterations here (docs/results/performance.md)
  solver: gmres       # fewer products with the matrix than BiCGSTAB at this loose tolerance (docs/results/performance.md)
shifting:
  enabled: true
  A: 1.3333          # A cfl = 0.4, the diffusion number of the shift's explicit step: above it the particles disorder; A alone is the shift per unit time, whose diffusion damps the vortex (docs/results/cavityTimeStep.md)
  maxShift: 0.3       # dx per step (cfl dx): the bound per step as at cfl 0.2 with 0.2, which keeps particles off the wall at the downstream lid corner (docs/results/stability.md)
  limiter: bounded    # the corrected velocity within the range of the data around the particle: without it the downstream lid corner empties at t = 9.4 (grad u is singular there)
referenceVelocity: 100
steadyStateTolerance: 1.0e-5   # relative kinetic-energy change over one write interval; a looser one stops while the deviation still falls
projectionTheta: 0.6           # theta projection: less numerical damping than the classical theta = 1 (IsphSolver.hpp; docs/results/stability.md)
