id: hil-station-keeping-serial
title: Station keeping over a serial line (HIL path, a pseudo-terminal pair), reference system as its own process
category: integration
tags: [hil, serial, station_keeping]
requirements: [REQ-SIL-EQUIV]
purpose: >
  The same control system over a serial line, the HIL path of thesis 4.4.2, on a
  pseudo-terminal pair instead of a cable: the same strings and telegrams as over TCP, at
  115200 baud 8N1. It must hold station as it does in process.
preconditions:
  - Minerva, Kirkeby master parameter set (appendix A.1.1)
  - no current, no waves; the ship stationary above the setpoint
vessel: minerva-kirkeby-master
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 60 s
link: {kind: serial, pacing: lockstep, options: {serial_device: pty}}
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
    after: dp_on + 20 s
  - name: horizontal position error max
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dp_on + 20 s
  - name: heading error RMS
    expect: rms(wrap(truth.yaw - cmd.setpoint.heading)) < 2 deg
    unit: deg
    after: dp_on + 20 s
  - name: depth error RMS
    expect: rms(truth.down - cmd.setpoint.depth) < 0.2 m
    after: dp_on + 20 s
