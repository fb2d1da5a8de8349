extends: _minerva-dp.yaml
id: fmea-depth-frozen
title: Pressure gauge frozen
fmea: [FMEA-DEPTH-FROZEN]
requirements: [REQ-ALARM-FROZEN, REQ-DR]
tags: [fmea, minerva, pressure]
requires:
  sensors: [hipap, pressure]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: depth_freeze
    at: 60 s
    sensor_fault: {sensor: pressure, kind: freeze}
criteria:
  - name: frozen alarm within 10 s
    expect: raised(cs.alarm.sensor_frozen_pressure, within=10 s, after=depth_freeze)
  - name: depth error below 1 m over 60 s
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 1 m
    during: [depth_freeze, depth_freeze + 60 s]
