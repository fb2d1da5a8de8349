extends: _minerva.yaml
id: current-surge-windup
title: A current surge that saturates the thrusters, then stops
tags: [minerva, dp, current, saturation]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
requirements: [REQ-DP-SATURATION, REQ-ENV-EXCESS]
purpose: >
  For 60 s the current (0.9 m/s) is beyond what the thrusters can hold, so they saturate and
  the vehicle is pushed off; then the current stops. A controller whose integral kept
  winding up while saturated overshoots far past the setpoint on the way back (integrator
  wind-up); with anti-windup the return is clean.
environment:
  current: {model: constant, speed: 0.0, direction: 0}
  seabed: {depth: 150}
duration: 200 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: surge
    at: 20 s
    environment: {current: {model: constant, speed: 0.9, direction: 0}}
  - name: calm
    at: 80 s
    environment: {current: {model: constant, speed: 0.0, direction: 0}}
criteria:
  - name: overshoot on the way back below 5 m (wind-up would carry it about 20 m past)
    expect: min(truth.north) > -5 m
    after: calm
  - name: back within 0.5 m of the setpoint
    expect: final(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.5 m
  - name: no thruster declared failed while saturated
    expect: always(not ${vessel.any_thruster_alarm.horizontal})
