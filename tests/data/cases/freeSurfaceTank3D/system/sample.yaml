analytic:
  - {name: hydrostatic_pressure, field: pressure, expression: "1 - y"}
