freeSurface:
  enabled: true
  pressure: 0
  condition: particleCentre   # p = 0 at the surface particles (the edge condition gave larger surface pressures in the splash)
  repulsion: 4                # keeps thin sheets and closing gaps apart: without it the run stops at T = 3.5 (docs/results/damBreak2D.md)
wallClearance: 0.5            # the film along the floor is all surface particles: nothing else keeps it off the wall
ppe:
  tolerance: 1.0e-6
shifting:
  enabled: true
  A: 2.0
referenceVelocity: 1.5   # sqrt(2 g 2a), the free-fall speed from the column's top: the time step at the start
