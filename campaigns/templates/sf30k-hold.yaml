# Template of the SF 30k capability campaigns (not a test case of the program: it lies
# outside testcases/). One probe: the reference DP system holds SF 30k at 100 m from t = 0
# in a constant current; the probe fails when the vehicle is 2 m off its setpoint (the run
# ends then: a failing probe is short). The campaign sets the current's speed and direction,
# and appends the thruster failure under test to the events.
id: sf30k-hold
title: SF 30k holds station in a constant current
category: performance
tags: [sf30k, capability]
requirements: [REQ-DP-CURRENT]
vessel: sf30k-berg
environment:
  current: {model: constant, speed: 0.3, direction: 0}
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 60 s
seed: 6
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: lost
    when: hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) > 2 m
    end: position lost
criteria:
  - name: horizontal footprint
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
