density: 1
viscosity: 3.125   # Re = U L / nu = 100 * 100 / 3.125 = 3200
