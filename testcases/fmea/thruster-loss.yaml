extends: _minerva-dp.yaml
id: fmea-thruster-loss
title: Loss of horizontal thruster ${thruster}, each carrying load
fmea: [FMEA-THR-LOSS]
requirements: [REQ-THR-DETECT, REQ-THR-HEADING, REQ-THR-DRIFT]
tags: [fmea, minerva, thruster]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference
  # the case's requirements (REQ-THR-DRIFT: position given up, heading and depth kept; a
  # 10 s detection) are those of a layout a single loss leaves short of a horizontal DOF;
  # a redundant one answers to REQ-THR-REDUNDANT (fmea-sf30k-thruster-loss)
  thrusters: {horizontal: 1, redundant: false}
purpose: >
  The DP system detects the lost horizontal thruster from its missing response, raises the
  alarm, removes it and reallocates. Detection is required of a thruster that carries load
  (REQ-THR-DETECT): a 0.15 m/s current toward 160 deg, 20 deg off the bow's reciprocal,
  loads every horizontal thruster (about 14 N on each aft one, 5 N on the lateral one), so
  the loss of any of them is observable in the motion. (In the base's 0.1 m/s toward 45 deg
  thruster 4 carried about 1.5 N, and whether its loss was seen within 10 s was a matter of
  the seed.) Minerva cannot hold three horizontal degrees of freedom with two horizontal
  thrusters: heading and depth are kept, horizontal position is given up, and it may then
  drift with the water but not be driven away (REQ-THR-DRIFT: below 2 U_c T = 27 m in the
  90 s after the loss).
matrix:
  # every horizontal thruster of the vessel (Minerva: [1, 4, 5])
  thruster: {from: thrusters, where: {axis: horizontal}}
environment:
  current: {model: constant, speed: 0.15, direction: 160}
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: thruster_loss
    at: 60 s
    thruster_failure: {thruster: "${thruster}", mode: loss}
criteria:
  - name: failure alarm within 10 s, not before
    expect: raised(cs.alarm.thruster_failure_${thruster}, within=10 s, after=thruster_loss)
  - name: heading kept within 20 deg (priority over position)
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 20 deg
    after: thruster_loss
  - name: depth kept within 0.5 m
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    after: thruster_loss
  - name: no runaway, displacement from the pre-loss position below 2 U_c T (27 m)
    expect: max(hypot(truth.north - baseline(truth.north, thruster_loss, 10 s), truth.east - baseline(truth.east, thruster_loss, 10 s))) < 27 m
    after: thruster_loss
