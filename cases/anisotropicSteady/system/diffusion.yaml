form: hessian
timeScheme: steady
solve: {solver: gmres, preconditioner: amgStandard, tolerance: 1.0e-10, maxIterations: 2000, restart: 100}
