extends: _minerva-dp.yaml
id: fmea-link-corrupt
title: 30 % of the thruster telegrams corrupted
fmea: [FMEA-LINK-CORRUPT]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, link]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
purpose: >
  A share of the thruster telegrams fails its checksum and is discarded on the vehicle side;
  the thrusters hold their last good command between good telegrams. Position keeping must
  go on as before. That the bench really corrupted telegrams is a self-check of the bench.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: corrupt
    at: 60 s
    link_fault: {kind: corrupt, params: {probability: 0.3}}
criteria:
  - name: the bench corrupted telegrams (self-check of the fault injection)
    expect: final(link.corrupted) > 0
    kind: bench
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: corrupt
  - name: the corruption adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), corrupt, 20 s)) < 0.5 m
    after: corrupt
