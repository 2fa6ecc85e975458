kernel: wendlandC2
hOverDx: 1.5                     # support 3 dx: more neighbours in thin sheets and spray (reached T = 4.3 at a / dx = 25, against 3.6 with 1.3)
laplacian: FULL_INVERSE2
gradient: CORRECTED_GRADIENT    # linear-exact also on the truncated support of the surface
