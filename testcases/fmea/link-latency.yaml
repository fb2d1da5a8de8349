extends: _minerva-dp.yaml
id: fmea-link-latency
title: 0.3 s added latency on the link
fmea: [FMEA-LINK-LATENCY]
tags: [fmea, minerva, link]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: latency
    at: 30 s
    link_fault: {kind: latency, params: {extra: 0.3}}
criteria:
  - name: horizontal error below 1 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: latency
