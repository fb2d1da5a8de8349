extends: _minerva-dp.yaml
id: fmea-thruster-loss
title: Loss of horizontal thruster ${thruster}
fmea: [FMEA-THR-LOSS]
tags: [fmea, minerva, thruster]
purpose: >
  The DP system detects the lost horizontal thruster from its missing response, raises the
  alarm, removes it and reallocates. Minerva cannot hold three horizontal degrees of freedom
  with two horizontal thrusters: the reference system's documented priority (docs/control.md,
  allocation.dof_priority) keeps depth and heading and gives up horizontal position, which
  may then drift no faster than the 0.1 m/s current (9 m over the 90 s after the loss).
matrix:
  thruster: ["1", "4", "5"]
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
  - name: heading kept within 10 deg (priority over position)
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 10 deg
    after: thruster_loss
  - name: depth kept within 0.5 m
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    after: thruster_loss
  - name: horizontal drift no faster than the current (below 10 m)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 10 m
    after: thruster_loss
