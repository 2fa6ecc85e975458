ppe: {tolerance: 1.0e-8}
shifting: {enabled: true, A: 2.0}
referenceVelocity: 1
# second order in dt: the operators built at the step's midpoint, x^n + dt u^n / 2 (docs/results/firstOrderSuspects.md)
timeScheme: midpoint
projectionTheta: 0.5
