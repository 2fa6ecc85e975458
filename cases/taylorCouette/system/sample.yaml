# Radial probes across the gap against the analytic solution u_theta = A r + B / r (A = -1/3, B = 4/3) and its
# pressure p = rho (A^2 r^2 / 2 + 2 A B ln r - B^2 / (2 r^2)), shifted to zero mean over the annulus as the solver's.
# Deviations are divided by omega R1 = 1 (the reference velocity: the largest wall speed).
interpolation: quadratic   # exact for quadratic fields: no O(h^2) smoothing bias of the probes at curved profiles
lines:
  - name: u_theta_east        # theta = 0: u_theta = u_y
    start: [1, 0]
    end: [2, 0]
    points: 41
    field: velocity
    component: 1
    reference: {file: constant/analytic_utheta.csv, axis: 0}
  - name: u_theta_north       # theta = 90 degrees: u_theta = -u_x
    start: [0, 1]
    end: [0, 2]
    points: 41
    field: velocity
    component: 0
    reference: {file: constant/analytic_utheta.csv, axis: 1, valueScale: -1}
  - name: pressure_east
    start: [1, 0]
    end: [2, 0]
    points: 41
    field: pressure
    reference: {file: constant/analytic_pressure.csv, axis: 0}
# Over every fluid particle: u = (A + B / r^2) (-y, x), and the pressure up to its mean.
analytic:
  - name: velocity
    field: velocity
    expression: ["-(-1/3 + (4/3) / (x^2 + y^2)) * y", "(-1/3 + (4/3) / (x^2 + y^2)) * x"]
  - name: pressure
    field: pressure
    expression: "(1/18) * (x^2 + y^2) - (4/9) * ln(x^2 + y^2) - (8/9) / (x^2 + y^2)"
    zeroMean: true
