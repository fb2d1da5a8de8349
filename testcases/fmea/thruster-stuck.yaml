extends: _minerva-dp.yaml
id: fmea-thruster-stuck
title: Port aft thruster stuck at 30 % shaft speed
fmea: [FMEA-THR-STUCK]
tags: [fmea, minerva, thruster]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: stuck
    at: 30 s
    thruster_failure: {thruster: "4", mode: stuck, params: {speed_fraction: 0.3}}
criteria:
  - name: failure alarm within 15 s
    expect: raised(cs.alarm.thruster_failure_4, within=15 s, after=stuck)
  - name: horizontal error below 3 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 3 m
    after: stuck
