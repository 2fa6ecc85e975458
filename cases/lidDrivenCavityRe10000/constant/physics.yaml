density: 1
viscosity: 1       # Re = U L / nu = 100 * 100 / 1 = 10 000
