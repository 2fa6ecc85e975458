# One step, for the projection monitor (ppe.monitorInterval) at the first step's operators.
application: isph
dimension: 2
startTime: 0
endTime: 0.0012
cfl: 0.1
writeInterval: 0.0012
