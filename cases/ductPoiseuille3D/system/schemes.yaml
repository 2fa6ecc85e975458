kernel: wendlandC2
hOverDx: 1.2
neighbourSearch: cellList
laplacian: FULL_INVERSE2
gradient: QUADRATIC_GRADIENT
