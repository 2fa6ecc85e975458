kernel: wendlandC2
hOverDx: 1.3
laplacian: FULL_INVERSE2
gradient: CORRECTED_GRADIENT
