freeSurface:
  enabled: true        # the top of the water: p = 0 on it (FreeSurface.cpp)
  pressure: 0
ppe:
  tolerance: 1.0e-8
shifting:
  enabled: true        # at rest it does nothing (D = A h |u| dt); it is on to show it keeps the surface still
referenceVelocity: 1   # sqrt(g H): the time step before anything moves
