# Centreline probes, fitted by quadratic MLS, compared with Ghia et al. (1982) at Re = 10 000, the only reference
# there is at this Reynolds number. Ghia's solution is steady; the flow at Re = 10 000 may not be, so the deviation
# is a report, not a target (../shared/reference/botella1998 for Ghia's own error at Re = 1000).
interpolation: quadratic
lines:
  - name: u_vertical_centreline
    start: [50.0, 0]
    end: [50.0, 100]
    points: 101
    field: velocity
    component: 0
    reference: {file: constant/ghia1982_re10000_u.csv, axis: 1, coordinateScale: 100, valueScale: 100}
  - name: v_horizontal_centreline
    start: [0, 50.0]
    end: [100, 50.0]
    points: 101
    field: velocity
    component: 1
    reference: {file: constant/ghia1982_re10000_v.csv, axis: 0, coordinateScale: 100, valueScale: 100}
