extends: _minerva-dp.yaml
id: fmea-imu-drift
title: Compass heading drifting at 0.1 deg/s
fmea: [FMEA-IMU-DRIFT]
requirements: [REQ-REF-DRIFT]
tags: [fmea, minerva, imu]
requires:
  sensors: [hipap, imu]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
purpose: >
  A single compass cannot be checked against another heading reference: the heading follows
  the drift (a finding for redundancy), but position keeping must stay within 2 m.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: imu_drift
    at: 60 s
    sensor_fault: {sensor: imu, kind: drift, field: heading, rate: 0.1}
criteria:
  - name: position error below 2 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
    after: imu_drift
