# An example test case: station keeping in calm water on the project's own vessel.
# Run it with `hilbench run cases/`; change it, copy it, and read hilbench's docs/testcases.md.
id: station-keeping
title: Station keeping in calm water, my ROV
category: functional
tags: [dp, station_keeping]
requirements: [REQ-STATION]
purpose: >
  The control system holds a fixed setpoint in still water on the vehicle's own sensor pack.
vessel: my-rov            # fixtures/vessels/my-rov.yaml, found by name (see hilbench.toml)
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 60 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command:
      mode: dp
      setpoint: {north: 0, east: 0, depth: 100, heading: 0}
criteria:
  - name: horizontal position error RMS
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.3 m
    after: dp_on + 30 s
  - name: horizontal position error max
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dp_on + 30 s
  - name: heading error RMS
    expect: rms(wrap(truth.yaw - cmd.setpoint.heading)) < 2 deg
    unit: deg
    after: dp_on + 30 s
  - name: depth error RMS
    expect: rms(truth.down - cmd.setpoint.depth) < 0.2 m
    after: dp_on + 30 s
