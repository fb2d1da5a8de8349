extends: _minerva-dp.yaml
id: fmea-thruster-degraded
title: Port aft thruster at half capacity
fmea: [FMEA-THR-DEGRADED]
tags: [fmea, minerva, thruster]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: degraded
    at: 30 s
    thruster_failure: {thruster: "4", mode: reduced, params: {fraction: 0.5}}
criteria:
  - name: horizontal error below 1 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: degraded
