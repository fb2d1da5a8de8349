id: sil-station-keeping-tcp
title: Station keeping over the SIL link (TCP, lockstep), reference system as its own process
category: integration
tags: [sil, tcp, station_keeping]
requirements: [REQ-SIL-EQUIV]
purpose: >
  The reference DP system runs as its own process (hilbench control) and reaches the bench
  over TCP in lockstep: Navipac and ROV strings in, 28-byte thruster telegrams out, operator
  commands and status as JSON lines (thesis 4.4.2, appendix B.2.1). It must hold station as
  it does in process.
preconditions:
  - Minerva, Kirkeby master parameter set (appendix A.1.1)
  - no current, no waves; the ship stationary above the setpoint
vessel: minerva-kirkeby-master
environment:
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 120 s
link: {kind: tcp, pacing: lockstep}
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
    after: dp_on + 30 s
  - name: horizontal position error max
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dp_on + 30 s
  - name: heading error RMS
    expect: rms(wrap(truth.yaw - cmd.setpoint.heading)) < 2 deg
    unit: deg
    after: dp_on + 30 s
  - name: depth error RMS
    expect: rms(truth.down - cmd.setpoint.depth) < 0.2 m
    after: dp_on + 30 s
