extends: _minerva-dp.yaml
id: fmea-thruster-reversed
title: Lateral thruster wired in reverse
fmea: [FMEA-THR-REVERSED]
tags: [fmea, minerva, thruster]
purpose: >
  A thruster wired in reverse turns the control loop's feedback positive in the DOF it
  serves. The DP system must see the response opposite to the command and remove the
  thruster; from then on it is Minerva with a lost lateral thruster (see fmea-thruster-loss):
  heading kept, position given up, no runaway.
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: reversed
    at: 30 s
    thruster_failure: {thruster: "1", mode: reversed}
criteria:
  - name: failure alarm within 10 s
    expect: raised(cs.alarm.thruster_failure_1, within=10 s, after=reversed)
  - name: heading kept within 10 deg (priority over position once it is removed)
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 10 deg
    after: reversed
  - name: no runaway (horizontal drift below 10 m)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 10 m
    after: reversed
