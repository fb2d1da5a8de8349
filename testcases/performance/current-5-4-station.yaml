id: current-station-keeping
title: Station keeping in 0.3 m/s north and 0.2 m/s west current, Minerva at 100 m
category: performance
tags: [minerva, current, station_keeping]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
requirements: [REQ-DP-CURRENT]
purpose: Issue #6's current case at working depth, below the waves.
vessel: minerva-kirkeby-master
environment:
  current: {model: constant, speed: 0.3606, direction: 326.31}
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 200 s
seed: 4
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
criteria:
  - name: horizontal position error RMS after settling
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dp_on + 60 s
