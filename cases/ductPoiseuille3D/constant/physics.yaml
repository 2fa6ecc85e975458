density: 1
viscosity: 0.1
bodyForce: [1, 0, 0]
