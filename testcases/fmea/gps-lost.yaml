extends: _minerva-dp.yaml
id: fmea-gps-lost
title: Ship GPS lost
fmea: [FMEA-GPS-LOST]
requirements: [REQ-ALARM-LOST, REQ-FAULT-MINOR]
tags: [fmea, minerva, gps, position_reference]
requires:
  sensors: [gps, hipap]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
purpose: >
  With the ship stationary, losing its GPS leaves the HiPAP fixes referenced to the last ship
  position: the DP system raises the sensor alarm and keeps station.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: gps_dropout
    at: 60 s
    sensor_fault: {sensor: gps, kind: dropout}
criteria:
  - name: GPS alarm within 5 s
    expect: raised(cs.alarm.sensor_lost_gps, within=5 s, after=gps_dropout)
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: gps_dropout
  - name: losing the GPS adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), gps_dropout, 20 s)) < 0.5 m
    after: gps_dropout
