extends: _minerva-dp.yaml
id: fmea-link-corrupt
title: 30 % of the thruster telegrams corrupted
fmea: [FMEA-LINK-CORRUPT]
tags: [fmea, minerva, link]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: corrupt
    at: 30 s
    link_fault: {kind: corrupt, params: {probability: 0.3}}
criteria:
  - name: horizontal error below 1 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: corrupt
  - name: corrupted telegrams were discarded
    expect: final(link.corrupted) > 0
