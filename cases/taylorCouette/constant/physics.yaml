density: 1
viscosity: 0.1   # Re = omega R1 (R2 - R1) / nu = 10
