id: strongest-current
title: Strongest current Minerva holds, current toward ${direction} deg
category: performance
tags: [minerva, current, capability]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
requirements: [REQ-DP-CURRENT]
purpose: >
  A capability test in one item per direction: the current starts at the 0.36 m/s of the
  thesis's section 5.4 (REQ-DP-CURRENT), grows by 0.1 m/s every 40 s and the run ends when
  the vehicle is 2 m off its setpoint. The measured value is the current it was lost at
  (0.76 m/s if never): lost only after the first 40 s, at 0.46 m/s or more, means it held the
  required 0.36 m/s.
matrix:
  direction: [0, 90]
vessel: minerva-kirkeby-master
environment:
  current: {model: constant, speed: 0.36, direction: "${direction}"}
  seabed: {depth: 150}
initial: {north: 0, east: 0, depth: 100, heading: 0}
duration: 200 s
seed: 6
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - {name: c04, at: 40 s, environment: {current: {model: constant, speed: 0.46, direction: "${direction}"}}}
  - {name: c05, at: 80 s, environment: {current: {model: constant, speed: 0.56, direction: "${direction}"}}}
  - {name: c06, at: 120 s, environment: {current: {model: constant, speed: 0.66, direction: "${direction}"}}}
  - {name: c07, at: 160 s, environment: {current: {model: constant, speed: 0.76, direction: "${direction}"}}}
  - name: lost
    when: hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) > 2 m
    end: position lost
criteria:
  - name: current at which position was lost
    expect: final(env.current.speed) > 0.36 m/s
    description: the run ends when the vehicle is 2 m off; the current then is its limit
