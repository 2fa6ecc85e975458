application: operators
dimension: 2
startTime: 0
endTime: 1.0
writeInterval: 0.5
libs: [FullInverse2]
