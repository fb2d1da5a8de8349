extends: _minerva-dp.yaml
id: fmea-hipap-frozen
title: HiPAP output frozen for 60 s (valid flag still set)
fmea: [FMEA-HIPAP-FROZEN]
requirements: [REQ-ALARM-FROZEN, REQ-DR]
tags: [fmea, minerva, hipap, position_reference]
requires: {sensors: [hipap]}  # the faulted sensor
purpose: >
  A frozen position reference keeps its valid flag, as real frozen sensors do: the DP system
  must notice the repeated values, stop fusing them and dead reckon.
duration: 180 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: hipap_freeze
    at: 60 s
    sensor_fault: {sensor: hipap, kind: freeze, duration: 60}
criteria:
  - name: frozen alarm within 10 s
    expect: raised(cs.alarm.sensor_frozen_hipap, within=10 s, after=hipap_freeze)
  - name: position error below 2 m while frozen
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
    during: [hipap_freeze, hipap_freeze + 60 s]
