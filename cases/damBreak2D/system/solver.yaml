freeSurface:
  enabled: true
  pressure: 0
  condition: particleCentre   # p = 0 at the surface particles (the edge condition gave larger surface pressures in the splash)
  repulsion: 4                # keeps thin sheets and closing gaps apart: without it the run stops at T = 3.5 (docs/results/damBreak2D.md)
wallClearance: 0.5            # the film along the floor is all surface particles: nothing else keeps it off the wall
# The volume: the divergence-free projection alone lets it drift by 4.5 % to T = 20. The stabilised ISPH's density
# relaxation holds it, and collisions keep the surface particles of thin sheets apart, which nothing else does: with
# the relaxation alone two of them met at T = 16.25 and the guard stopped the run (docs/results/damBreak2D.md).
densityRelaxation: 0.1        # the fraction of each interior particle's density error removed per reference step (Asai et al. 2012)
surfaceCollision: {enabled: true, distance: 0.5}   # approaching pairs closer than 0.5 dx with a surface or spray particle stop closing (Lee et al. 2011)
# Past the impact, thin films run along the walls and spray falls back onto them. Without the next two settings
# the run stops at T = 6.75 (a / dx = 50): a wall particle's mirror point behind a one-particle film is extrapolated
# from a few nearly collinear particles (their velocity noise times 400), and film rows of the PPE Laplacian with
# large wrong-sign weights, tied to those walls, give pressures of -4e5 Pa (docs/results/damBreak2D.md).
wallInterpolationLimit: 5     # the mirror weights' Lebesgue constant at most 5 (blended with Shepard's above it)
positiveLaplacian: {enabled: true, ratio: 0.1}   # PPE rows with wrong-sign weights over 0.1 of the diagonal blended toward NORMAL's
ppe:
  tolerance: 1.0e-6
shifting:
  enabled: true
  A: 2.0
referenceVelocity: 1.5   # sqrt(2 g 2a), the free-fall speed from the column's top: the time step at the start
