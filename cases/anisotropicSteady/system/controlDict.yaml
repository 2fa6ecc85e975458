# A manufactured steady solution on the unit disk under a diffusivity of anisotropy ratio 1000 whose principal axis
# turns across the disk (README.md). One implicit solve.
application: diffusion
dimension: 2
startTime: 0
endTime: 0
writeFields: [phi, exact]
