title: Station keeping at 100 m
category: functional
tags: [dp, station_keeping]
vessel: minerva
environment:
  current: {model: constant, speed: 0.3, direction: 45}
  seabed: {depth: 300}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 2 min
seed: 1
events:
  - name: dp_on
    at: 0
    command:
      mode: dp
      setpoint: {north: 0, east: 0, depth: 100, heading: 0}
criteria:
  - name: horizontal position
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.3 m
    marginal: 0.25 m
    after: dp_on + 30 s
