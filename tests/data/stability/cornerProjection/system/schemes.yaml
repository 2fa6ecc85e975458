kernel: wendlandC2
hOverDx: 1.2                     # support 2.4 dx, ~18 neighbours; a smaller h leaves too few neighbours at the lid corners (docs/results/stability.md)
neighbourSearch: cellList
laplacian: FULL_INVERSE2        # PPE and viscous term
gradient: QUADRATIC_GRADIENT    # pressure gradient, divergence, shifting correction: exact for quadratics (docs/results/stability.md)
