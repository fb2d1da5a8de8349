id: thesis-5-4-waves-current
title: "Thesis section 5.4: near the surface in 1 m / 5 s waves and 0.36 m/s current, degraded HiPAP"
category: performance
tags: [minerva, waves, current, hipap]
requires:
  vessel: [minerva-kirkeby-master]
  sensors: [hipap]
  because: it repeats the thesis's section 5.4 simulation of Minerva
requirements: [REQ-DP-CURRENT]
purpose: >
  The additional simulation of thesis section 5.4: close to the surface in waves of 1 m
  amplitude and 5 s period, a current of 0.3 m/s north and 0.2 m/s west, HiPAP noise and
  update rate made significantly worse. 140 s of station keeping at heading 45 deg, then a
  move of about 11 m north and 0.3 m west, turning to face north, and station keeping there.
preconditions:
  - depth 6 m, where the waves' orbital velocity is about 0.6 m/s (e^(-k z), k = 0.161 rad/m)
  - HiPAP noise 0.6 m, updates every 2 s (three times and half the nominal figures)
vessel: minerva-kirkeby-master
sensors:
  overrides:
    hipap: {noise: 0.6, rate: 0.5}
environment:
  current: {model: constant, speed: 0.3606, direction: 326.31}   # 0.3 N, 0.2 W
  waves: {model: regular, amplitude: 1.0, period: 5.0, direction: 0}
  seabed: {depth: 60}
initial: {north: 0, east: 0, depth: 6, heading: 45}
duration: 250 s
seed: 5
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 6, heading: 45}}
  - name: move_north
    at: 140 s
    command: {setpoint: {north: 11, east: -0.3, heading: 0}}
criteria:
  - name: horizontal position error RMS while holding
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    during: [dp_on + 40 s, move_north - 0.1 s]
  - name: the waves move the vehicle (orbital motion visible in heave)
    expect: std(truth.w) > 0.05
    during: [dp_on + 40 s, move_north - 0.1 s]
  - name: reaches the new position within 1.5 m in 100 s
    expect: eventually(hypot(truth.north - 11, truth.east + 0.3) < 1.5 m)
    during: [move_north, move_north + 100 s]
  - name: stays above the seabed and below the surface
    expect: always(truth.down > 1 m)
