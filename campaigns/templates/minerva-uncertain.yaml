# Template of the model-uncertainty Monte Carlo (campaigns/minerva-uncertainty.yaml):
# testcases/performance/model-uncertainty.yaml without its matrix of five draws.
id: minerva-uncertain
title: Station keeping with the plant's model off by up to 30 %
category: performance
tags: [minerva, uncertainty, station_keeping]
requirements: [REQ-DP-STATION, REQ-DP-CURRENT]
purpose: >
  The control system knows the nominal Kirkeby model; the plant's added mass and damping are
  each multiplied by a factor drawn from [0.7, 1.3] (the thesis's "Vessel Parameters"
  uncertainty), differently for every seed. Robust tuning holds for every draw.
seed: 11
vessel: minerva-kirkeby-master
uncertainty: {enabled: true, spread: [0.7, 1.3]}
environment:
  current: {model: constant, speed: 0.2, direction: 30}
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: horizontal position error RMS after settling
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 0.5 m
    after: dp_on + 60 s
  - name: depth error RMS
    expect: rms(truth.down - cmd.setpoint.depth) < 0.2 m
    after: dp_on + 60 s
