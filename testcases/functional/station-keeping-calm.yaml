id: station-keeping-calm
title: Station keeping in calm water, Minerva
category: functional
tags: [dp, station_keeping, minerva]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
requirements: [REQ-DP-STATION, REQ-DP-HEADING, REQ-DP-DEPTH]
purpose: >
  The reference DP system holds a fixed setpoint in still water on the default sensor pack
  (HiPAP, ship GPS, pressure gauge, IMU, DVL), as in the thesis's SIL run (section 5.2).
preconditions:
  - the first 60 s after DP on (the start-up) are not judged
  - Minerva, Kirkeby master parameter set (appendix A.1.1)
  - no current, no waves; the ship stationary above the setpoint
vessel: minerva-kirkeby-master
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 300 s
seed: 1
events:
  - name: dp_on
    at: 0 s
    command:
      mode: dp
      setpoint: {north: 0, east: 0, depth: 100, heading: 0}
criteria:
  - name: horizontal position error RMS
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.3 m
    marginal: 0.25 m
    after: dp_on + 60 s
  - name: horizontal position error max
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dp_on + 60 s
  - name: heading error RMS
    expect: rms(wrap(truth.yaw - cmd.setpoint.heading)) < 2 deg
    unit: deg
    after: dp_on + 60 s
  - name: depth error RMS
    expect: rms(truth.down - cmd.setpoint.depth) < 0.2 m
    after: dp_on + 60 s
