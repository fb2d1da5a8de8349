extends: _minerva-dp.yaml
id: fmea-hipap-lost
title: HiPAP lost for 60 s
fmea: [FMEA-HIPAP-LOST]
requirements: [REQ-ALARM-LOST, REQ-DR]
tags: [fmea, minerva, hipap, position_reference]
requires: {sensors: [hipap]}  # the faulted sensor
purpose: >
  With the only position reference gone the DP system must raise the alarm, dead reckon
  on DVL and compass with a bounded drift, and take the fixes back when they return.
duration: 180 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: hipap_dropout
    at: 60 s
    sensor_fault: {sensor: hipap, kind: dropout, duration: 60}
criteria:
  - name: hipap_lost alarm within 5 s, not before
    expect: raised(cs.alarm.hipap_lost, within=5 s, after=hipap_dropout)
  - name: dead-reckoned drift below 2 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
    during: [hipap_dropout, hipap_dropout + 60 s]
  - name: recovered within 1 m in 30 s after the fixes return, and kept
    expect: settles(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), 1 m, within=30 s)
    after: hipap_dropout + 60 s
