id: model-uncertainty
title: Station keeping with the plant's model off by up to 30 % (draw ${draw})
category: performance
tags: [minerva, uncertainty, station_keeping]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
requirements: [REQ-DP-STATION, REQ-DP-CURRENT]
purpose: >
  The control system knows the nominal Kirkeby model; the plant's added mass and damping are
  each multiplied by a factor drawn from [0.7, 1.3] (the thesis's "Vessel Parameters"
  uncertainty), differently for every seed. Robust tuning holds for every draw.
matrix:
  draw: [11, 12, 13, 14, 15]   # the seed of each draw (not named `seed`: --seeds adds [seed=...])
seed: "${draw}"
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
