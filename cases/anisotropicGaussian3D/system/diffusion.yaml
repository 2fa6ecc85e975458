form: hessian
timeScheme: crankNicolson
solve: {solver: gmres, preconditioner: ilu0, tolerance: 1.0e-10}
