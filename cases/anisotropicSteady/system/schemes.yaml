kernel: wendlandC2
hOverDx: 1.3
hessian: FULL_INVERSE2_HESSIAN   # K : grad grad phi
gradient: CORRECTED_GRADIENT     # (div K) . grad phi
