# The pressure against rho g (H - y) at every fluid particle at the end (deviation.md), and every 0.1 time units
# the pressure on the floor and the water's top (the highest fluid particle's edge: H while the surface is flat).
analytic:
  - name: hydrostatic_pressure
    field: pressure
    expression: "1 - y"
probes:
  interval: 0.1
  points:
    - {name: p_floor, position: [0.5, 0], field: pressure}
  fronts:
    - {name: top, start: [0.5, 0], direction: [0, 1], width: 0.5}
