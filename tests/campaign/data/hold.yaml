# A short probe for the campaign tests: 4 s of Minerva holding station in a current.
id: hold-short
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
duration: 4 s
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
