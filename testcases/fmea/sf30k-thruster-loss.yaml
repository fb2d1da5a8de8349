id: fmea-sf30k-thruster-loss
title: SF 30k, loss of horizontal thruster ${thruster} (redundant vectored layout)
category: failure
tags: [fmea, sf30k, thruster]
requires:
  vessel: [sf30k-berg]
  because: the SF 30k's four vectored horizontal thrusters and its 60 s detection are the subject
fmea: [FMEA-THR-LOSS]
requirements: [REQ-THR-DETECT, REQ-THR-REDUNDANT]
purpose: >
  SF 30k's four vectored horizontal thrusters are redundant for surge, sway and yaw: after
  the loss is detected and the thruster removed, the other three still hold position within
  2 m and heading within 20 deg (REQ-THR-REDUNDANT), judged from the loss on; the loss is
  declared within 60 s (REQ-THR-DETECT for a redundant layout: the others hold position
  meanwhile, and the operator must know of the lost redundancy before a second failure). The loss comes
  at 120 s, when SF 30k has settled against the current (its start-up offset in 0.3 m/s
  reaches 1.8 m at 30 s and is gone by about 90 s); at 40 s, as before, the loss fell into
  the start-up and its detection time and the position's maximum were those of the start-up. The 0.3 m/s current flows toward 200 deg, 20 deg
  off the stern: holding against it takes forward thrust on all four horizontal thrusters
  (about 1.3 : 0.6 for 2 and 3 against 1 and 4, from cos 20 +- sin 20), so each one carries
  load and its loss is observable. (Toward 45 deg, as before, thrusters 1 and 4 carried
  nothing; straight along the surge axis the vessel holds in reverse thrust, the weak
  direction, whose start-up offset is still near 2 m when the thruster is lost.)
matrix:
  thruster: ["1", "2", "3", "4"]
vessel: sf30k-berg
sensors:
  overrides:
    hipap: {behaviour: []}
environment:
  current: {model: constant, speed: 0.3, direction: 200}
  seabed: {depth: 300}
initial: {north: 0, east: 0, depth: 200, heading: 0}
duration: 220 s
seed: 3
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 200, heading: 0}}
  - name: thruster_loss
    at: 120 s
    thruster_failure: {thruster: "${thruster}", mode: loss}
criteria:
  - name: failure alarm within 60 s, not before (the position is held meanwhile)
    expect: raised(cs.alarm.thruster_failure_${thruster}, within=60 s, after=thruster_loss)
  - name: position held within 2 m, the transient included
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 2 m
    after: thruster_loss
  - name: heading held within 20 deg, the transient included
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 20 deg
    after: thruster_loss
