# The 3D anisotropic Gaussian (README.md of cases/anisotropicGaussian): K = R_z(pi/4) diag(0.2, 1, 0.5) R_z^T.
application: diffusion
dimension: 3
startTime: 0
endTime: 0.02
deltaT: 1.25e-3         # Crank-Nicolson, 16 steps (dt = 0.04 / n)
writeInterval: 0.01
writeFields: [phi, exact]
