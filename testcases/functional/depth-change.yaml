extends: _minerva.yaml
id: depth-change
title: Depth change 100 m to 110 m, Minerva
tags: [minerva, dp, depth]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
requirements: [REQ-DP-DEPTH]
purpose: >
  A 10 m dive at a held horizontal position. The reference model shapes the dive so the
  thrusters can follow it: the vehicle arrives without overshooting out of its arrival band (REQ-DP-DEPTH: 0.3 m, the band it must settle in). A reference model tuned faster than the vehicle (the speed and acceleration limits
  reached at once, then braking harder than the heave thrust allows) overshoots.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dive
    at: 20 s
    command: {setpoint: {depth: 110}}
criteria:
  - name: depth settles within 0.3 m in 90 s
    expect: settles(truth.down - cmd.setpoint.depth, 0.3 m, within=90 s)
    after: dive
  - name: no overshoot out of the 0.3 m arrival band
    expect: max(truth.down - cmd.setpoint.depth) < 0.3 m
    after: dive
  - name: horizontal position held in the 1 m footprint
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dive
