# Template of the Minerva capability campaigns (not a test case of the program: it lies
# outside testcases/). One probe: the reference DP system holds Minerva at 100 m from t = 0
# in a constant current; the probe fails when the vehicle is 2 m off its setpoint (the run
# ends then: a failing probe is short). The campaign sets the current's speed and direction,
# and appends the thruster failure under test to the events.
id: minerva-hold
title: Minerva holds station in a constant current
category: performance
tags: [minerva, capability]
requirements: [REQ-DP-CURRENT]
vessel: minerva-kirkeby-master
sensors:
  overrides:
    hipap: {behaviour: []}   # the capability is the vehicle's, not the HiPAP's bad days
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
