extends: _minerva.yaml
id: depth-change
title: Depth change 100 m to 110 m, Minerva
tags: [minerva, dp, depth]
requirements: [REQ-DP-DEPTH]
purpose: >
  A 10 m dive at a held horizontal position. The reference model shapes the dive so the
  thrusters can follow it: the vehicle arrives without overshooting by more than 2 % of the
  change. A reference model tuned faster than the vehicle (the speed and acceleration limits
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
  - name: overshoot below 0.2 m (2 % of the change)
    expect: max(truth.down) < 110.2 m
    marginal: 110.1 m
    after: dive
  - name: horizontal position held
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dive
