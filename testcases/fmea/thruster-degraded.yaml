extends: _minerva-dp.yaml
id: fmea-thruster-degraded
title: Port aft thruster at half capacity
fmea: [FMEA-THR-DEGRADED]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, thruster]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
purpose: >
  Thruster 4 delivers half its thrust from 60 s on: no alarm is required (FMEA-THR-DEGRADED),
  the integral action absorbs it; the position keeping must not suffer (REQ-FAULT-MINOR).
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: degraded
    at: 60 s
    thruster_failure: {thruster: "4", mode: reduced, params: {fraction: 0.5}}
criteria:
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: degraded
  - name: the degraded thruster adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), degraded, 20 s)) < 0.5 m
    after: degraded
