extends: _minerva-dp.yaml
id: fmea-depth-drift
title: Pressure gauge drifting at 1 cm/s
fmea: [FMEA-DEPTH-DRIFT]
tags: [fmea, minerva, pressure]
purpose: The depth follows the drift (undetectable); horizontal station keeping is unaffected.
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: depth_drift
    at: 30 s
    sensor_fault: {sensor: pressure, kind: drift, rate: 0.01}
criteria:
  - name: horizontal position error below 1 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: depth_drift
