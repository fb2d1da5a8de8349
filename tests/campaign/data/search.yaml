id: search-small
title: Limiting current toward 90 deg, intact and after losing the lateral thruster
template: hold.yaml
parameters:
  failure:
    set:
      - path: "events[+]"
        value: {name: failure, at: 0 s, thruster_failure: {thruster: "${value}", mode: loss}}
  direction: {set: [environment.current.direction], unit: deg}
  speed: {set: [environment.current.speed], unit: m/s}
grid:
  failure: [null, "1"]
  direction: [90]
search: {parameter: speed, low: 0.1, high: 1.7, tolerance: 0.4}
report: {angle: direction}
