extends: _minerva-dp.yaml
id: fmea-thruster-reversed
title: Lateral thruster wired in reverse
fmea: [FMEA-THR-REVERSED]
tags: [fmea, minerva, thruster]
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
  - name: no runaway (horizontal error below 5 m)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 5 m
    after: reversed
