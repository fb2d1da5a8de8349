id: search-small
title: Limiting current at two directions, intact and after losing thruster 4
template: hold.yaml
parameters:
  direction: {set: [environment.current.direction], unit: deg}
  failure:
    set:
      - path: "events[+]"
        value: {name: failure, at: 0 s, thruster_failure: {thruster: "${value}", mode: loss}}
  speed: {set: [environment.current.speed], unit: m/s}
grid:
  failure: [null, "4"]
  direction: [0, 90]
search: {parameter: speed, low: 0.1, high: 1.3, tolerance: 0.3}
report: {angle: direction}
