extends: _minerva-dp.yaml
id: fmea-link-latency
title: 0.3 s added latency on the link
fmea: [FMEA-LINK-LATENCY]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, link]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: latency
    at: 60 s
    link_fault: {kind: latency, params: {extra: 0.3}}
criteria:
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: latency
  - name: the latency adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), latency, 20 s)) < 0.5 m
    after: latency
