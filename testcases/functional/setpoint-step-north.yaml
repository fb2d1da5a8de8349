extends: _minerva.yaml
id: setpoint-step-north
title: 10 m setpoint step to the north, Minerva
tags: [minerva, dp, setpoint]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference
  vessel: [minerva-*]
  because: >-
    REQ-DP-SETPOINT's 60 s is a 10 m move at Minerva's working speed; SF 30k's step is sf30k-station-keeping (80 s). On SF 30k the reference system's depth reached 0.69 m on this step (REQ-DP-DEPTH 0.5 m while manoeuvring): docs/vehicles.md
requirements: [REQ-DP-SETPOINT, REQ-DP-DEPTH, REQ-DP-HEADING]
purpose: >
  A 10 m setpoint change settles within 0.5 m in less than 60 s with less than 20 %
  overshoot, while depth and heading are held.
preconditions:
  - station keeping at the origin for 20 s before the step
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: step
    at: 20 s
    command: {setpoint: {north: 10}}
criteria:
  - name: settles within 0.5 m in 60 s
    expect: settles(truth.north - cmd.setpoint.north, 0.5 m, within=60 s)
    after: step
  - name: overshoot below 20 % (2 m past the new setpoint)
    expect: max(truth.north - cmd.setpoint.north) < 2 m
    after: step
  - name: depth held
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    after: step
  - name: heading held
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 5 deg
    unit: deg
    after: step
