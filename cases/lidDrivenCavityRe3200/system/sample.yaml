# Centreline probes, fitted by quadratic MLS, compared with Ghia et al. (1982) at Re = 3200, the only reference
# there is at this Reynolds number (its own error at Re = 1000 is about 0.01 U in v; ../shared/reference/botella1998).
interpolation: quadratic
lines:
  - name: u_vertical_centreline
    start: [50.0, 0]
    end: [50.0, 100]
    points: 101
    field: velocity
    component: 0
    reference: {file: constant/ghia1982_re3200_u.csv, axis: 1, coordinateScale: 100, valueScale: 100}
  - name: v_horizontal_centreline
    start: [0, 50.0]
    end: [100, 50.0]
    points: 101
    field: velocity
    component: 1
    reference: {file: constant/ghia1982_re3200_v.csv, axis: 0, coordinateScale: 100, valueScale: 100}
