extends: _minerva-dp.yaml
id: fmea-hipap-high-variance
title: HiPAP noise five times its nominal level
fmea: [FMEA-HIPAP-VARIANCE]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, hipap, position_reference]
requires: {sensors: [hipap]}  # the faulted sensor
purpose: A noisy position reference (multipath) must not shake the vehicle off station.
duration: 180 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: noisy
    at: 60 s
    sensor_fault: {sensor: hipap, kind: noise_scale, factor: 5}
criteria:
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: noisy
  - name: the noise adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), noisy, 20 s)) < 0.5 m
    after: noisy
