kernel: wendlandC2
hOverDx: 1.3
neighbourSearch: cellList
# output = model[kind](input), evaluated in this order.
operators:
  - output: phi_interp
    model: SHEPARD
    kind: interpolation
    input: phi
  - output: grad_phi
    model: CORRECTED_GRADIENT
    kind: gradient
    input: phi
  - output: grad_phi_sph
    model: UNCORRECTED_GRADIENT
    kind: gradient
    input: phi
  - output: lap_phi
    model: FULL_INVERSE2
    kind: laplacian
    input: phi
  - output: hess_phi
    model: FULL_INVERSE2_HESSIAN
    kind: hessian
    input: phi
    diffusivity: [0.6, 0.6, -0.4]   # also hess_phi_anisotropic = K : grad grad phi, K = R(pi/4) diag(0.2, 1) R(pi/4)^T
