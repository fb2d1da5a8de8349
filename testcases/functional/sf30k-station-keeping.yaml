id: sf30k-station-keeping
title: Station keeping in calm water, then a 10 m step north, SF 30k
category: functional
tags: [sf30k, dp, station_keeping, setpoint]
requires:
  vessel: [sf30k-berg]
  because: the reference system's SF 30k tuning is the subject, and the step limit is scaled to the SF 30k
requirements: [REQ-DP-STATION, REQ-DP-SETPOINT, REQ-DP-HEADING]
purpose: The reference system's SF 30k tuning holds position and moves 10 m.
vessel: sf30k-berg
environment:
  seabed: {depth: 150}   # DVL bottom lock (range 90 m)
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 220 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: step
    at: 120 s
    command: {setpoint: {north: 10}}
criteria:
  - name: horizontal position error RMS while holding
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.3 m
    during: [dp_on + 60 s, step - 0.1 s]  # up to the sample before the step
  - name: heading error RMS
    expect: rms(wrap(truth.yaw - cmd.setpoint.heading)) < 2 deg
    unit: deg
    after: dp_on + 60 s
  - name: step settles within 0.5 m in 80 s (SF 30k's 60 s of REQ-DP-SETPOINT scaled by its slower working speed)
    expect: settles(truth.north - cmd.setpoint.north, 0.5 m, within=80 s)
    after: step
