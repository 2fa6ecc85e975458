density: 1
viscosity: 1
