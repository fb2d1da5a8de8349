id: minerva-envelope
title: Minerva DP capability envelope, intact and after each single thruster loss
description: >
  DNV-ST-0111 level 3 (time-domain simulation) capability plot: for each of 36 directions
  of a constant current, the strongest current in which the reference DP system keeps
  Minerva within 2 m of its setpoint for 60 s (campaigns/templates/minerva-hold.yaml), with
  all five thrusters and after the loss of each one at t = 0, found by bisection to
  0.05 m/s. Checked against testcases/performance/strongest-current.yaml at 0 and 90 deg
  (tests/campaign/test_shipped.py states how).
template: templates/minerva-hold.yaml
parameters:
  failure:
    description: "the thruster lost at t = 0 (none: intact)"
    set:
      - path: "events[+]"
        value: {name: failure, at: 0 s, thruster_failure: {thruster: "${value}", mode: loss}}
  direction: {set: [environment.current.direction], unit: deg, description: the current's direction (toward)}
  speed: {set: [environment.current.speed], unit: m/s, description: the current's speed}
grid:
  failure: [null, "1", "2", "3", "4", "5"]
  direction: {from: 0, to: 350, step: 10}
search: {parameter: speed, low: 0.05, high: 1.0, tolerance: 0.05}
keep_logs: {failures: false, worst: 3}
report: {angle: direction}
