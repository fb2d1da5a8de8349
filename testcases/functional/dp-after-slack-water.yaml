extends: _minerva.yaml
id: dp-after-slack-water
title: DP switched on again after idling while the current went slack
tags: [minerva, dp, mode]
requires: {sensors: [hipap]}  # DP holds position on an absolute position reference (HiPAP or another USBL)
requirements: [REQ-DP-SETPOINT]
purpose: >
  DP holds the vehicle for two minutes against a 0.3 m/s current toward east, so the
  controller's integral comes to hold that current's force. The operator sets DP idle, the
  current goes slack, and DP is switched on again to bring the vehicle back. The force
  integrated against a current that is no longer there must not carry over: it would push
  the vehicle west, past the setpoint, until it unwinds.
environment:
  current: {model: constant, speed: 0.3, direction: 90}
duration: 220 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: idle
    at: 120 s
    command: {mode: idle}
  - name: slack
    at: 125 s
    environment: {current: null}
  - name: dp_again
    at: 140 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: returns without overshooting west of the setpoint by more than 0.5 m
    expect: min(truth.east - cmd.setpoint.east) > -0.5 m
    after: dp_again
  - name: back within 0.5 m of the setpoint within 60 s
    expect: eventually(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) < 0.5 m, within=60 s)
    after: dp_again
