kernel: wendlandC2
hOverDx: 1.3
hessian: FULL_INVERSE2_HESSIAN   # K : grad grad phi (the hessian form); twoGradients uses the gradient alone
gradient: CORRECTED_GRADIENT     # (div K) . grad phi (zero here: K is constant), and the twoGradients baseline
