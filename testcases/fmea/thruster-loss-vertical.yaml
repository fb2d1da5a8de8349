extends: _minerva-dp.yaml
id: fmea-thruster-loss-vertical
title: Loss of vertical thruster ${thruster}
fmea: [FMEA-THR-LOSS]
requirements: [REQ-THR-VERTICAL]
tags: [fmea, minerva, thruster]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
purpose: >
  One of Minerva's two vertical thrusters lost: the other can hold the 5 N of net buoyancy and
  the roll moment it now makes is taken by the metacentric restoring moment. The DP system
  holds depth and position on the rest. No alarm is asserted: in the four controlled DOF the
  two vertical thrusters have the same column and cannot be told apart (a 6-DOF detector
  using the roll the survivor causes could) — a finding in the FMEA worksheet.
matrix:
  # every vertical thruster of the vessel (Minerva: [2, 3])
  thruster: {from: thrusters, where: {axis: vertical}}
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: thruster_loss
    at: 60 s
    thruster_failure: {thruster: "${thruster}", mode: loss}
criteria:
  - name: depth kept within 1 m
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 1 m
    after: thruster_loss
  - name: horizontal position within 2 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
    after: thruster_loss
