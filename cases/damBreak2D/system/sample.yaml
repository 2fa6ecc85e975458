# Probes every 1 ms: the surge front along the floor (Z = front / a), and the pressure on the far wall at 0.1a and 0.4a.
probes:
  interval: 0.001
  fronts:
    - {name: front, start: [0, 0], direction: [1, 0], width: 0.005715}
  points:
    - {name: p_wall_0.1a, position: [0.2286, 0.005715], field: pressure}
    - {name: p_wall_0.4a, position: [0.2286, 0.02286], field: pressure}
