extends: _minerva.yaml
id: dp-after-idle
title: DP switched on after 40 s adrift in a current
tags: [minerva, dp, mode]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
requirements: [REQ-DP-SETPOINT]
purpose: >
  The vehicle drifts for 40 s with DP idle in a 0.2 m/s current, then DP is switched on to
  bring it back to the setpoint. Whatever the controller integrated before the mode change
  must not carry over: the return must not overshoot the setpoint by more than 1 m.
environment:
  current: {model: constant, speed: 0.2, direction: 90}
  seabed: {depth: 150}
duration: 160 s
events:
  - name: idle
    at: 0 s
    command: {mode: idle, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dp_on
    at: 40 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: returns without overshooting west of the setpoint by more than 1 m
    expect: min(truth.east) > -1 m
    after: dp_on
  - name: back within 1 m of the setpoint
    expect: final(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
