# A Gaussian spreading under a constant anisotropic diffusivity, with its exact solution (README.md).
application: diffusion
dimension: 2
startTime: 0
endTime: 0.02
deltaT: 2.5e-4          # Crank-Nicolson, 80 steps: its time error is below the spatial one at this spacing
writeInterval: 0.005
writeFields: [phi, exact]
