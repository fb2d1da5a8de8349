extends: _minerva-dp.yaml
id: fmea-hipap-wild-points
title: HiPAP wild points every 10 s on average (24 times the sea-trial rate)
fmea: [FMEA-HIPAP-WILD]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, hipap, position_reference]
requires: {sensors: [hipap]}  # the faulted sensor
purpose: >
  Large outliers must be rejected before they reach the observer: the position stays within
  1 m and the rejections are reported.
duration: 180 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: wild_points
    at: 60 s
    sensor_fault: {sensor: hipap, kind: wild_points, mean_interval: 10, magnitude: 8}
criteria:
  - name: a rejection is reported
    expect: eventually(cs.alarm.hipap_wild_point > 0)
    after: wild_points
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: wild_points
  - name: the wild points add at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), wild_points, 20 s)) < 0.5 m
    after: wild_points
