extends: _minerva-dp.yaml
id: fmea-hipap-high-variance
title: HiPAP noise five times its nominal level
fmea: [FMEA-HIPAP-VARIANCE]
tags: [fmea, minerva, hipap, position_reference]
purpose: A noisy position reference (multipath) must not shake the vehicle off station.
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: noisy
    at: 30 s
    sensor_fault: {sensor: hipap, kind: noise_scale, factor: 5}
criteria:
  - name: position error RMS below 1 m
    expect: rms(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: noisy
