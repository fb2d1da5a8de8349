extends: _minerva-dp.yaml
id: fmea-thruster-loss
title: Loss of thruster ${thruster}
fmea: [FMEA-THR-LOSS]
tags: [fmea, minerva, thruster]
purpose: >
  The DP system detects the lost thruster from its missing response, raises the alarm,
  removes it and reallocates. Minerva cannot hold three horizontal degrees of freedom with
  two horizontal thrusters: the documented priority keeps depth and heading and lets the
  horizontal position go no further than 5 m.
matrix:
  thruster: ["1", "2", "3", "4", "5"]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: thruster_loss
    at: 30 s
    thruster_failure: {thruster: "${thruster}", mode: loss}
criteria:
  - name: failure alarm within 10 s, not before
    expect: raised(cs.alarm.thruster_failure_${thruster}, within=10 s, after=thruster_loss)
  - name: no runaway (horizontal error below 5 m)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 5 m
    after: thruster_loss
